# expect: 5: anchors and aliases
root:
  sequence:
    memory: true
    children: [&n {success: {}}, *n]
