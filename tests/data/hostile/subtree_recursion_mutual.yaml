# expect: 4: recursive subtree (a -> b -> a)
subtrees:
  a: {root: {b: {}}}
  b: {root: {a: {}}}
root:
  a: {}
