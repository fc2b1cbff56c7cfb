format: activesense-lens
format_version: 1
width: 640
height: 480
table_position_fx_fy_cx_cy_sigma:
  rows: 3
  cols: 6
  dt: d
  data: [0, 500, 500, 320, 240, 0.5, 100, 900, 900, 320, 240, 0.5, 200, 1500, 1500, 321, 239, 0.6]
distortion_k1_k2_p1_p2_k3:
  rows: 3
  cols: 5
  dt: d
  data: [-0.28, 0.09, 0.0012, -0.0007, -0.012, -0.1, 0.02, 0, 0, 0, 0, 0, 0, 0, 0]
