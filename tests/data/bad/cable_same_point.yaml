# a cable from a point to itself
name: cable_same
dimension: 2
elements:
  - {kind: anchor, name: A, position: [0, 0]}
  - {kind: point, name: B, coordinates: [xb, zb], mass: 1}
  - kind: cable
    name: C
    points: [A, A]
