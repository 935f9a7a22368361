# a distance constraint of zero length
name: zero_length
dimension: 2
elements:
  - {kind: anchor, name: O, position: [0, 0]}
  - {kind: point, name: A, coordinates: [xa, za], mass: 1}
  - kind: distance
    name: link
    points: [O, A]
    length: 0
