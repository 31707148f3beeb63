# A small office (scripts/make_office_map.py): 20 m x 12 m, rooms off a 2 m corridor,
# doorways 0.9 m and 2 m wide. ROS map_server format.
image: office.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
