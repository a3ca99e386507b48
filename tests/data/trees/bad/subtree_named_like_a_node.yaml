# expect: 3: subtree 'swing' has the name of a node type
subtrees:
  swing:
    root: {idle: {duration_s: 1}}
root:
  swing: {}
