<?xml version="1.0" encoding="UTF-8"?>
<!-- A dependency index 0 (indices start at 1). Written for the runner's tests.
     expect: ModelStructure/InitialUnknowns/Unknown (line 13): dependencies entry "0" is not the index of a ScalarVariable (there are 2) -->
<fmiModelDescription fmiVersion="2.0" modelName="R" guid="{r-1}">
  <CoSimulation modelIdentifier="r"/>
  <TypeDefinitions><SimpleType name="Count"><Integer min="0"/></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="1"/></Outputs>
    <InitialUnknowns><Unknown index="2" dependencies="0 1"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
