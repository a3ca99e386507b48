# expect: 18: subtree calls nested more than 16 deep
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
  l13: {root: {sequence: {memory: true, children: [{l12: {}}, {l12: {}}]}}}
  l14: {root: {sequence: {memory: true, children: [{l13: {}}, {l13: {}}]}}}
  l15: {root: {sequence: {memory: true, children: [{l14: {}}, {l14: {}}]}}}
  l16: {root: {sequence: {memory: true, children: [{l15: {}}, {l15: {}}]}}}
  l17: {root: {sequence: {memory: true, children: [{l16: {}}, {l16: {}}]}}}
  l18: {root: {sequence: {memory: true, children: [{l17: {}}, {l17: {}}]}}}
  l19: {root: {sequence: {memory: true, children: [{l18: {}}, {l18: {}}]}}}
  l20: {root: {sequence: {memory: true, children: [{l19: {}}, {l19: {}}]}}}
  l21: {root: {sequence: {memory: true, children: [{l20: {}}, {l20: {}}]}}}
  l22: {root: {sequence: {memory: true, children: [{l21: {}}, {l21: {}}]}}}
  l23: {root: {sequence: {memory: true, children: [{l22: {}}, {l22: {}}]}}}
  l24: {root: {sequence: {memory: true, children: [{l23: {}}, {l23: {}}]}}}
  l25: {root: {sequence: {memory: true, children: [{l24: {}}, {l24: {}}]}}}
  l26: {root: {sequence: {memory: true, children: [{l25: {}}, {l25: {}}]}}}
  l27: {root: {sequence: {memory: true, children: [{l26: {}}, {l26: {}}]}}}
  l28: {root: {sequence: {memory: true, children: [{l27: {}}, {l27: {}}]}}}
  l29: {root: {sequence: {memory: true, children: [{l28: {}}, {l28: {}}]}}}
  l30: {root: {sequence: {memory: true, children: [{l29: {}}, {l29: {}}]}}}
root: {l30: {}}
