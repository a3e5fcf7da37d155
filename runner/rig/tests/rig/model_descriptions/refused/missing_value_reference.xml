<?xml version="1.0" encoding="UTF-8"?>
<!-- A variable without a value reference. Written for the runner's tests.
     expect: <ScalarVariable name="u"> (line 8) has no valueReference attribute (required) -->
<fmiModelDescription fmiVersion="2.0" modelName="R" guid="{r-1}">
  <CoSimulation modelIdentifier="r"/>
  <TypeDefinitions><SimpleType name="Count"><Integer min="0"/></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" causality="input"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>
