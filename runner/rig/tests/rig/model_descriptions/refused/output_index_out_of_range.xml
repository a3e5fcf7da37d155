<?xml version="1.0" encoding="UTF-8"?>
<!-- An output index beyond the last variable. Written for the runner's tests.
     expect: ModelStructure/Outputs/Unknown (line 12): index="3" is not the index of a ScalarVariable (there are 2) -->
<fmiModelDescription fmiVersion="2.0" modelName="R" guid="{r-1}">
  <CoSimulation modelIdentifier="r"/>
  <TypeDefinitions><SimpleType name="Count"><Integer min="0"/></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs>
    <Unknown index="3"/>
  </Outputs></ModelStructure>
</fmiModelDescription>
