# expect: 5: unknown node type 'forward_brachiaton' | did you mean 'forward_brachiation'
version: 1
include: [../../../../trees/lib/brachiation.yaml]
root:
  forward_brachiaton: {controller: pd}
