# expect: 2: no 'root:' node
subtrees:
  pause:
    root: {idle: {duration_s: 1}}
