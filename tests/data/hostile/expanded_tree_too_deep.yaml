# expect: 15: the expanded tree is more than 64 levels deep
subtrees:
  d0: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d1: {}}}}}}}}}}}}}
  d1: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d2: {}}}}}}}}}}}}}
  d2: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d3: {}}}}}}}}}}}}}
  d3: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d4: {}}}}}}}}}}}}}
  d4: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d5: {}}}}}}}}}}}}}
  d5: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d6: {}}}}}}}}}}}}}
  d6: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d7: {}}}}}}}}}}}}}
  d7: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d8: {}}}}}}}}}}}}}
  d8: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d9: {}}}}}}}}}}}}}
  d9: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d10: {}}}}}}}}}}}}}
  d10: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d11: {}}}}}}}}}}}}}
  d11: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d12: {}}}}}}}}}}}}}
  d12: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d13: {}}}}}}}}}}}}}
  d13: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d14: {}}}}}}}}}}}}}
  d14: {root: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {inverter: {child: {d15: {}}}}}}}}}}}}}
  d15: {root: {success: {}}}
root: {d0: {}}
