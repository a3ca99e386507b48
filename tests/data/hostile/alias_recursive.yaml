# expect: 2: anchors and aliases
root: &r {sequence: {memory: true, children: [*r]}}
