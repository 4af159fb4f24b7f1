within MoLib;
model Thing
  Real t = 2;
end Thing;
