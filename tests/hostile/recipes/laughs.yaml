# expect: 3:5: anchors and aliases (&name, *name) are not allowed
name: billion laughs
a0: &a0 [{wait: 1s}]
a1: &a1 [{sequence: *a0}, {sequence: *a0}, {sequence: *a0}, {sequence: *a0}, {sequence: *a0}]
a2: &a2 [{sequence: *a1}, {sequence: *a1}, {sequence: *a1}, {sequence: *a1}, {sequence: *a1}]
steps: *a2
