<?xml version="1.0" encoding="UTF-8"?>
<!-- Two parameters sharing one value reference: setting one would set the other. Written for the runner's tests.
     expect: <ScalarVariable name="c"> (line 9) has valueReference 4 of the Real parameter 'k' (line 8); aliases may share a value reference, but at most one of them may be an input or parameter -->
<fmiModelDescription fmiVersion="2.0" modelName="R" guid="{r-1}">
  <CoSimulation modelIdentifier="r"/>
  <TypeDefinitions><SimpleType name="Count"><Integer min="0"/></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="k" valueReference="4" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="c" valueReference="4" causality="parameter" variability="fixed"><Real start="2"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="5" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="3"/></Outputs><InitialUnknowns><Unknown index="3"/></InitialUnknowns></ModelStructure>
</fmiModelDescription>
