<?xml version="1.0" encoding="UTF-8"?>
<!-- A capability flag that is not a boolean. Written for the runner's tests.
     expect: <CoSimulation> (line 5): canInterpolateInputs="yes" is not a boolean (true, false, 1 or 0) -->
<fmiModelDescription fmiVersion="2.0" modelName="R" guid="{r-1}">
  <CoSimulation modelIdentifier="r" canInterpolateInputs="yes"/>
  <TypeDefinitions><SimpleType name="Count"><Integer min="0"/></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>
