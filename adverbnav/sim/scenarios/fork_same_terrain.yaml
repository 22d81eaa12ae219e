# A fork whose two branches are the same terrain, for said turns ("take the left road at the
# red barn"): nothing in the terrain tells the branches apart, only the turn does.
#  - 0-30 m: asphalt road; the red barn stands on its right at 18 m.
#  - at 30 m the road forks: an asphalt branch 30 degrees to the left and one 30 degrees to the
#    right, each 40 m long and as wide as the road.
# The run is judged by the branch the car is on at the end (no goal: either branch may be
# the one asked for).
name: fork_same_terrain
description: "asphalt road past a red barn to a fork of two asphalt branches (left and right)"
bounds: [-20.0, -45.0, 85.0, 45.0]
seed: 11
background:
  material: grass
  patches:
    - {material: tall grass, share: 0.2, scale_m: 6.0}
roads:
  - id: main
    material: asphalt road
    width_m: 3.5
    markings: true
    start: [0.0, 0.0, 0.0]
    segments: [{straight: 30.0}]
  - id: left
    material: asphalt road
    width_m: 3.5
    start: {road: main, s_m: 30.0, turn_deg: 30.0}
    segments: [{straight: 40.0}]
  - id: right
    material: asphalt road
    width_m: 3.5
    start: {road: main, s_m: 30.0, turn_deg: -30.0}
    segments: [{straight: 40.0}]
objects:
  - {kind: red barn, along: {road: main, s_m: 18.0, offset_m: -9.0}, heading_deg: 90.0}
  - {kind: tree, at: [8.0, 9.0]}
  - {kind: bush, at: [14.0, 6.5], variant: 1}
  - {kind: tree, at: [50.0, 0.0], variant: 2}
  - {kind: bush, at: [40.0, 2.0]}
start: {along: {road: main, s_m: 2.0}}
time_limit_s: 22.0
