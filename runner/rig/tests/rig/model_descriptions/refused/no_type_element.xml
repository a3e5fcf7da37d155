<?xml version="1.0" encoding="UTF-8"?>
<!-- A variable without a type element (fmpy refuses it too). Written for the runner's tests.
     expect: <ScalarVariable name="v"> (line 9) has no type element: one of <Real>, <Integer>, <Boolean>, <String> or <Enumeration> is required -->
<fmiModelDescription fmiVersion="2.0" modelName="R" guid="{r-1}">
  <CoSimulation modelIdentifier="r"/>
  <TypeDefinitions><SimpleType name="Count"><Integer min="0"/></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="v" valueReference="1" causality="output"/>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>
