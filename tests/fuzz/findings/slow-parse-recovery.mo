within ModelicaCompliance.Components.Prefixes;

ml f;
  end R;

  connector C
    output Real f;
  end C;

  connector CR
    flow R r;
    Rwithin ModelicaCompliance.Components.Conexditional;

model ConstantConditionDecl
  extends Icons.TestCase;

  Real x = 3 if true;
  Real y = 5 if false;

  annotation (
    __ModelicaAssociation(TestCase(shouwithin ModelicaComplianceSoicp.ng.NameLookup.Composite;

package OperatorFunctionLookupViaComp
  extends Icons.TestPackage;
 
  operator record OR
    Real x;

    encapsulated operator function '+'
      import ModelicaCompliance.Scoping.NameLwithin Modelicawithin ModelicaCompliance.Arrays.Indexing;

model ArrayIndexent(StopTime = 0.01),
    Documentation(ingCompliance.Operators.Relational;

model LessThanEqual
  extends Icons.TestCase;

  constantx = 1.0);
    OR or2(x = 2.0);
    OR or3 = or1.'+'(or1, or2);

    annotation (
      __ModelicaAssociation(TestCase(shouldPass = false, section = {"5.3.2"})),
      exWithEnd3
  extends Icons.TestCase ;p 

arameter InPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPons.TestCase;

  Real x = 3 if true;
  Real y = 5 if false;

  annotation (
    __ModelicaAssociation(TestCase(shouwithin ModelicaComplianceSoicp.ng.NameLookup.Composite;

package OperatorFunctionLookupViaComp
  extends Icons.TestPackage;
 
  operator record OR
    Real x;

    encapsulated operator function '+'
      import ModelicaCompliance.Scoping.NameLwithin Modelicawithin ModelicaCompliance.Arrays.Indexing;

model ArrayInde  Real y2;
  Real y3;
algorithm
  when x > 2 then
    y1 := sin(x);
  end when;
  
equation 
  y2 = sin(y1);
  
algorithm
  when x > 2 then
    y3 := 2*x + y1 + y2;  
  end when;  
  
equation
  x = 2*time;

  assert(Util.compareReal(x, 2 * time), "x was not set correctly.");
  assert(Util.compareReal(y1, 0.0), "y1 was not set correctly.");
  assert(Util.compareReal(y2, 0.0), "y2 was not set correctly.");
  assert(Util.compareReal(y3, 0.0), "y3 was not set correctly.");

  annotation (
    __ModelicaAssociation(TestCase(shouldPass = true)),
    exns.TestCase;

  constantx = 1.0);
    OR or2(x = 2.0);
    OR or3 = or1.'+'(or1, or2);

    annotation (
      __ModelicaAssociation(TestCase(shouldPass = false, section = {"5.3.2"})),
      exWithEnd3
  extends Icons.TestCase ;p 

arameter InPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPPons.TestCase;

  Real x = 3 if true;
  Real y = 5 if false;

  annotation (
    __ModelicaAssociation(TestCase(shouwithin ModelicaComplianceSoicp.ng.NameLookup.Composite;

package OperatorFunctionLookupViaComp
  extends Icons.TestPackage;
 
  operator record OR
    Real x;

    encapsulated operator function '+'
      import ModelicaCompliance.Scoping.NameLwithin Modelicawithin ModelicaCompliance.Arrays.Indexing;

model ArrayIndexent(StopTime = 0.01),
    Documentation(ingCompliance.Operators.Relational;

model LessThanEqual
  extends Icons.TestCase;

  constantx = 1.0);
    OR or2(x = 2.0);
    OR or3 = or1.'+'(or1, or2);

    annotation (
      __ModelicaAssociationnd Les;sThanEndqu
3;al0.01),
    Documentation(
      info = "<html>Tests c;

omponent declarations with constant conditions. This
        test only checks that it's possible to declare components with parameter
        conditions, not that they are actually handled correctly.</htmeal e;
  endwithin ModelicaCompliance.Classes.Specialized;

model RecordAlgorithm
  extends Icons.TestCase;

  record R
    Real x;,
  algorithm
 .-   x := 1.0;
  end R;

  R r;

  annotation (
    __Mododel FlowValidClassType
  extends Icons.TestCase;

  record R
    Real f;
  end R;

  connector C
    output Real f;
  end C;

  connector CR
    flow R r;
    Real e;
  endwithin ModelicaCompliance.Classes.Specialized;

model RecordAlgorithm
  extends Icons.TestCase;

  record R
    Real x;,
  algorithm
 .-   x := 1.0;
  end R;

  R r;

  annotation (
    __ModelicaAssociation(TestCase(shouldPass = false, sel>"));
end Constction = {"4.6"})),
    experiment(StopTime = 0.01),
    Documentation(
      info = "<html>Checks that algorithm sections are notpTime = 0.0and connector.</htantConditionDecl;
ml>"));
end Flowy dependent.</html>"));
ValidClassTend CyclicBindingPype;
arameters;
