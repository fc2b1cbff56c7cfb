%YAML:1.0
  b: 6
 c:
 - 1
