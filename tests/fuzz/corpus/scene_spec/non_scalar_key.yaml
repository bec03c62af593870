# A key that is a sequence, not a name (YamlMap::Finish).
tower:
  [a]: 1
