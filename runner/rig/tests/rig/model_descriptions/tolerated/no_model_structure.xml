<?xml version="1.0" encoding="UTF-8"?>
<!-- No <ModelStructure> (the schema requires one; the runner does not use it) and a Boolean
     start written as 1. Written for the runner's tests. -->
<fmiModelDescription fmiVersion="2.0" modelName="NoStructure" guid="{ns-1}">
  <CoSimulation modelIdentifier="nostructure"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="enabled" valueReference="0" causality="parameter" variability="fixed"><Boolean start="1"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>
