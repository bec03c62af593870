# A key that is a sequence, not a name (YamlMap::Finish).
[a]: 1
