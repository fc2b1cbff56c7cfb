%YAML:1.0
---
format: activesense-lens
format_version: 1
width: 640
height: 480
table_position_fx_fy_cx_cy_sigma: !!opencv-matrix
   rows: 100000
   cols: 6
   dt: d
   data: [ 0, 500, 500, 320, 240, 0.5, 100, 900, 900, 320, 240, 0.5, 200, 1500, 1500, 321, 239, 0.6 ]
