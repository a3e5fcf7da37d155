<?xml version="1.0" encoding="UTF-8"?>
<!-- A modelIdentifier that would point the binary elsewhere in the archive. Written for the runner's tests.
     expect: CoSimulation modelIdentifier "../r" cannot name a binary file -->
<fmiModelDescription fmiVersion="2.0" modelName="R" guid="{r-1}">
  <CoSimulation modelIdentifier="../r"/>
  <TypeDefinitions><SimpleType name="Count"><Integer min="0"/></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>
