<?xml version="1.0" encoding="UTF-8"?>
<!-- Attributes and elements outside the FMI 2.0 schema, as some exporters write them (fmpy's
     schema validation refuses them; the runner warns once per kind and ignores them).
     Namespaced extensions (ext:*) pass silently. Written for the runner's tests.
     warning: attribute 'solverName' on <CoSimulation> (line 10) is not part of the FMI 2.0 schema; ignored
     warning: attribute 'isTunable' on <ModelVariables/ScalarVariable> (2 times, first on line 13) is not part of the FMI 2.0 schema; ignored
     warning: element <ModelVariables/ScalarVariable/Comment> (line 15) is not part of the FMI 2.0 schema; ignored
     warning: element <BuildConfiguration> (line 23) is not part of the FMI 2.0 schema; ignored -->
<fmiModelDescription xmlns:ext="urn:example:vendor-extension" fmiVersion="2.0" modelName="Ext" guid="{ext-1}" ext:buildId="77">
  <CoSimulation modelIdentifier="ext" solverName="RK45"/>
  <DefaultExperiment stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" isTunable="false">
      <Real start="0"/>
      <Comment>drive</Comment>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" isTunable="false" ext:plot="true">
      <Real/>
      <ext:Display color="red"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2"/></Outputs></ModelStructure>
  <BuildConfiguration compiler="gcc"/>
</fmiModelDescription>
