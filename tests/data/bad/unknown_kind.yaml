# a model with an element kind underact does not know
name: unknown_kind
dimension: 2
elements:
  - kind: point
    name: A
    coordinates: [xa, za]
    mass: 1
  - kind: bungee
    name: S
