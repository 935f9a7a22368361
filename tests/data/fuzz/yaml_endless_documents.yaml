,#  distance constraint oF zero length
name: zero_lengt`
dimension: 2
elements:
  - {kind: anchor,‰‰‰‰‰‰‰‰‰‰‰‰sition: [0, 0]}
  - {k‰‰	‰‰‰‰‰‰‰‰‰ce
    name: link
    points: [O, A]
    length: 0
