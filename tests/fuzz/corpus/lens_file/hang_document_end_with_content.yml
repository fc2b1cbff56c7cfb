%YAML:1.0
---
format: ac%tiveE---
...--...ctA
-se-