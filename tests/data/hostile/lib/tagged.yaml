version: 1
subtrees:
  boom: {root: !!python/object/apply:os.system [echo hi]}
