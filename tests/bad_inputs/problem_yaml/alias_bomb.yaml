constants: {}
bomb:
  a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]
  c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]
  d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]
  e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]
  f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]
  g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]
  h: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g, *g]
  i: &i [*h, *h, *h, *h, *h, *h, *h, *h, *h, *h]
plant:
  A: [[-1, 0.5], [0, -2]]
  C: [[1, 0], [0, 1]]
  B: [[1], [0]]
  D: [[0], [1]]
  W: [[-0.5]]
  Bf: [[0], [1]]
  Df: [[0], [0]]
  Cd: [[1, 0, 0, 0]]
  X0: [1, 0, 0, 0]
supply:
  setting: hinf
tuning:
  alpha: 1
  lambda1: 0.1
  lambda2: 0.1
