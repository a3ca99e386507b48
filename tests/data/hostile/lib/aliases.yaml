version: 1
subtrees:
  a: &a {root: {success: {}}}
  b: *a
