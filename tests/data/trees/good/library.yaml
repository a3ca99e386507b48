# A library of subtrees for the loader tests; it has no root of its own.
version: 1
subtrees:
  pause:
    doc: Idle for a while.
    params: {duration_s: 0.5}
    root: {idle: {name: "pause ${duration_s} s", duration_s: $duration_s}}
  guarded_release:
    params: {kind: BR, limit_s: 1.0}
    root:
      timeout:
        duration_s: $limit_s
        child: {release: {kind: $kind}}
