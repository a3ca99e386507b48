# expect: 4: unknown parameter 'controler' of subtree 'forward_brachiation' | did you mean 'controller'
include: [../../../../trees/lib/brachiation.yaml]
root:
  forward_brachiation: {controler: tvlqr}
