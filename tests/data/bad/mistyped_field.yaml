# mass is not a number
name: mistyped
dimension: 2
elements:
  - kind: point
    mass: heavy
    name: A
    coordinates: [xa, za]
