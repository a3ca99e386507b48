# expect: 5: 'children' = [] | should be non-empty
root:
  selector:
    memory: false
    children: []
