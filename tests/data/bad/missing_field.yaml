# a point without its coordinates
name: missing_field
dimension: 2
elements:
  - kind: point
    name: A
    mass: 1
