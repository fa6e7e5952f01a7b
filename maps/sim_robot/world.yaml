# A furnished 16 x 10 m floor for `robot` and `robot_empty`: a loop of
# corridors around a central block of shelves, tables and chairs along the
# outer walls, pillars, a cabinet; a door in the west wall. The robot drives
# the loop (x 2.5..13.5, y 2.0 and 8.0) counter-clockwise.
name: sim_robot
walls:
  - [[0, 4.5], [0, 0], [16, 0], [16, 10], [0, 10], [0, 5.5]]
  - [[-1.6, 3.5], [-1.6, 6.5]]
door: {name: door, a: [0, 5.5], b: [0, 4.5]}
obstacles:
  - {name: shelf_south, box: {center: [8, 4.1], size: [7, 0.6], yaw_deg: 0}, height_m: 1.8}
  - {name: shelf_north, box: {center: [8, 5.9], size: [7, 0.6], yaw_deg: 0}, height_m: 1.8}
  - {name: shelf_west, box: {center: [4.7, 5], size: [0.6, 1.2], yaw_deg: 0}, height_m: 1.8}
  - {name: shelf_east, box: {center: [11.3, 5], size: [0.6, 1.2], yaw_deg: 0}, height_m: 1.8}
  - {name: table_1, table: {center: [5, 0.6], size: [1.6, 0.8], yaw_deg: 0, leg_radius: 0.03}, height_m: 0.75}
  - {name: table_2, table: {center: [11, 9.4], size: [1.6, 0.8], yaw_deg: 0, leg_radius: 0.03}, height_m: 0.75}
  - {name: chair_1, table: {center: [6.2, 0.55], size: [0.42, 0.42], yaw_deg: 0, leg_radius: 0.015}, height_m: 0.9}
  - {name: chair_2, table: {center: [9.8, 9.45], size: [0.42, 0.42], yaw_deg: 0, leg_radius: 0.015}, height_m: 0.9}
  - {name: counter, box: {center: [15.6, 5], size: [0.8, 3], yaw_deg: 0}, height_m: 1.15}
  - {name: cabinet, box: {center: [1.0, 9.6], size: [1.2, 0.6], yaw_deg: 0}, height_m: 1.9}
  - {name: pillar_2, circle: {center: [13.8, 0.5], radius: 0.2}, height_m: 3.0}
  - {name: pillar_3, circle: {center: [2.2, 0.5], radius: 0.2}, height_m: 3.0}
  - {name: bin, circle: {center: [8, 9.65], radius: 0.2}, height_m: 0.9}
zones:
  - {name: south_corridor, polygon: [[2, 0.5], [14, 0.5], [14, 3.6], [2, 3.6]]}
  - {name: north_corridor, polygon: [[2, 6.4], [14, 6.4], [14, 9.5], [2, 9.5]]}
seats: [[6.2, 0.55], [9.8, 9.45]]
