team: Example
let:
  h0(x): x * 2
  h1(x): h0(x) + h0(x)
  h2(x): h1(x) + h1(x)
  h3(x): h2(x) + h2(x)
  h4(x): h3(x) + h3(x)
  h5(x): h4(x) + h4(x)
  h6(x): h5(x) + h5(x)
  h7(x): h6(x) + h6(x)
  h8(x): h7(x) + h7(x)
  h9(x): h8(x) + h8(x)
  h10(x): h9(x) + h9(x)
  h11(x): h10(x) + h10(x)
  h12(x): h11(x) + h11(x)
  h13(x): h12(x) + h12(x)
  h14(x): h13(x) + h13(x)
  h15(x): h14(x) + h14(x)
  h16(x): h15(x) + h15(x)
  h17(x): h16(x) + h16(x)
roles:
  chase: {move: toward(ball), speed: h17(0.5)}
assign:
  - chase: {rest: true}
