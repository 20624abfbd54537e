,# a stray comma first: YAML::LoadAll looped forever on it (found by the fuzzer)
plant: 1
