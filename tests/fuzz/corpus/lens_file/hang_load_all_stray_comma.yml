,%YAMLmatri
   rows: 1 0000
   colc: 6
   dt: d
d t  aa: [ 2, 500, 500]
