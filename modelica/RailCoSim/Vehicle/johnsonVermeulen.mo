within RailCoSim.Vehicle;
function johnsonVermeulen "Creep saturation factor alpha(beta) of Johnson and Vermeulen (thesis eq. 3-18)"
  input Real beta(min = 0) "normalised unsaturated creep force |F'|/(mu*N)";
  output Real alpha "saturation factor: F = alpha*F'";
algorithm
  if beta < 3 then
    alpha := 1 - beta/3 + beta^2/27;
  else
    alpha := 1/beta;
  end if;
  annotation(Documentation(info = "<html>
<p>Improved Johnson-Vermeulen saturation (Horak and Wormley 1982, thesis eq. 3-18):
the saturated resultant is <code>|F| = mu N (beta - beta^2/3 + beta^3/27)</code>
for <code>beta &lt; 3</code> and <code>mu N</code> beyond, i.e.
<code>alpha = |F|/|F'| = 1 - beta/3 + beta^2/27</code> resp. <code>1/beta</code>.
Both branches and their first derivatives of <code>alpha*beta</code> agree at
<code>beta = 3</code> (value 1/3 resp. 1; slope 0), so no event is needed: the
branch is selected inside a function, which the embedded compiler evaluates
without event handling.</p></html>"));
end johnsonVermeulen;
