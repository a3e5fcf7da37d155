<?xml version="1.0" encoding="UTF-8"?>
<!-- A Real variable declared with an Integer type (fmpy accepts it; the runner ignores the
     type). Written for the runner's tests.
     warning: <ScalarVariable name="u"> (line 9): <Real declaredType="Count"> names a SimpleType of type Integer, not Real; the type is ignored -->
<fmiModelDescription fmiVersion="2.0" modelName="R" guid="{r-1}">
  <CoSimulation modelIdentifier="r"/>
  <TypeDefinitions><SimpleType name="Count"><Integer min="0"/></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real declaredType="Count" start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2"/></Outputs><InitialUnknowns><Unknown index="2"/></InitialUnknowns></ModelStructure>
</fmiModelDescription>
