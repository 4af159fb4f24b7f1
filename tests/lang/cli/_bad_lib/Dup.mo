model Dup
  Real x = 2;
end Dup;
