# expect: 6: the expanded tree has more than 500 nodes
subtrees:
  l0: {root: {success: {}}}
  l1: {root: {sequence: {memory: true, children: [{l0: {}}, {l0: {}}]}}}
  l2: {root: {sequence: {memory: true, children: [{l1: {}}, {l1: {}}]}}}
  l3: {root: {sequence: {memory: true, children: [{l2: {}}, {l2: {}}]}}}
  l4: {root: {sequence: {memory: true, children: [{l3: {}}, {l3: {}}]}}}
  l5: {root: {sequence: {memory: true, children: [{l4: {}}, {l4: {}}]}}}
  l6: {root: {sequence: {memory: true, children: [{l5: {}}, {l5: {}}]}}}
  l7: {root: {sequence: {memory: true, children: [{l6: {}}, {l6: {}}]}}}
  l8: {root: {sequence: {memory: true, children: [{l7: {}}, {l7: {}}]}}}
  l9: {root: {sequence: {memory: true, children: [{l8: {}}, {l8: {}}]}}}
  l10: {root: {sequence: {memory: true, children: [{l9: {}}, {l9: {}}]}}}
  l11: {root: {sequence: {memory: true, children: [{l10: {}}, {l10: {}}]}}}
  l12: {root: {sequence: {memory: true, children: [{l11: {}}, {l11: {}}]}}}
root: {l12: {}}
