# A key that is a sequence, not a name (YamlMap::Finish).
type: circumvolant
[a]: 1
