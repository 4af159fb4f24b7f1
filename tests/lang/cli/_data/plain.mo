model plain
  Real x = 1;
end plain;
