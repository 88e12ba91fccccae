kind: hydrostatic
liquid: [unclosed
