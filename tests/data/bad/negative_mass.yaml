# negative mass
name: negative_mass
dimension: 2
elements:
  - kind: point
    mass: -1
    name: A
    coordinates: [xa, za]
