# Expected one-line errors of the corpus files that cannot carry a '# expect:' header.
binary_png.yaml: '1: not UTF-8 text (byte 0x89)'
empty.yaml: '1: empty file'
