%YAML:1.0
---
# Avesссссс
 -L:1.0
---
# Avesссссс
 -
#per'&
# s head
#per'&
# s head wcale2ЪFЪ
# A 