name: broken
dimension: 2
elements:
  - {kind: point, name: A, coordinates: [x, z]
  - {kind: anchor, name: O, position: [0, 0]}
