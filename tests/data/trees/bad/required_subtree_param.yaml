# expect: 7: subtree 'hold' needs parameter 'duration_s'
subtrees:
  hold:
    params: {duration_s: null}
    root: {idle: {duration_s: $duration_s}}
root:
  hold: {}
