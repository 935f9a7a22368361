# a cable whose end points coincide at the initial configuration
name: cable_coincident
dimension: 2
elements:
  - {kind: anchor, name: A, position: [0, 0]}
  - {kind: point, name: B, coordinates: [xb, zb], mass: 1}
  - kind: cable
    name: C
    points: [A, B]
initial:
  positions: {xb: 0, zb: 0}
