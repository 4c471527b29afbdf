<Feature xmlns="http://www.sila-standard.org" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" Category="instruments" FeatureVersion="1.0" MaturityLevel="Draft" Originator="org.vtap" SiLA2Version="1.0" xsi:schemaLocation="http://www.sila-standard.org https://gitlab.com/SiLA2/sila_base/raw/master/schema/FeatureDefinition.xsd">
  <Identifier>TappedDensityTester</Identifier>
  <DisplayName>Tapped Density Tester</DisplayName>
  <Description>A tapped-density tester (USP &lt;616&gt; / Ph. Eur. 2.9.34): a sample is poured into a graduated cylinder, its
    bulk volume is read, the cylinder is tapped by a fixed drop and the volume is read again after given tap counts. The
    tester reports the bulk and tapped densities, the Hausner ratio and the compressibility (Carr) index. One test runs at a
    time. SI units throughout (volumes in m^3: 1 mL = 1e-6 m^3; densities in kg/m^3: 1 g/mL = 1000 kg/m^3).</Description>
  <Command>
    <Identifier>RunTapTest</Identifier>
    <DisplayName>Run Tap Test</DisplayName>
    <Description>Load the sample, pour it into the cylinder, read the bulk volume, tap with the chosen method and read the
      volume after every tap. Intermediate responses: one reading per tap (tap 0 is the poured bed). Response: the report a
      tester prints. Cancel with Cancel Tap Test: the taps already commanded finish, the cylinder rests, the tester is
      idle again.</Description>
    <Observable>Yes</Observable>
    <Parameter>
      <Identifier>Scenario</Identifier>
      <DisplayName>Scenario</DisplayName>
      <Description>The sample and the cylinder: the path of a vtap scenario YAML file on the tester's machine, or the
        scenario YAML text itself (a text with a line break is read as YAML).</Description>
      <DataType>
        <Constrained>
          <DataType>
            <Basic>String</Basic>
          </DataType>
          <Constraints>
            <MinimalLength>1</MinimalLength>
          </Constraints>
        </Constrained>
      </DataType>
    </Parameter>
    <Parameter>
      <Identifier>MethodPreset</Identifier>
      <DisplayName>Method Preset</DisplayName>
      <Description>The tap machine's method: scenario (the scenario's own tap section), paper_3mm_4hz (3 mm drop at 4 Hz),
        usp616_method2_low_drop (3 mm at 250 taps/min) or usp616_method1_high_drop (14 mm at 300 taps/min).</Description>
      <DataType>
        <Constrained>
          <DataType>
            <Basic>String</Basic>
          </DataType>
          <Constraints>
            <Set>
              <Value>scenario</Value>
              <Value>paper_3mm_4hz</Value>
              <Value>usp616_method2_low_drop</Value>
              <Value>usp616_method1_high_drop</Value>
            </Set>
          </Constraints>
        </Constrained>
      </DataType>
    </Parameter>
    <Parameter>
      <Identifier>TapSchedule</Identifier>
      <DisplayName>Tap Schedule</DisplayName>
      <Description>Cumulative tap counts at which the volume is read, strictly ascending (e.g. 10, 500, 1250); the last
        ends the test (the scenario's extension rule may add taps). Empty: the scenario's schedule.</Description>
      <DataType>
        <List>
          <DataType>
            <Constrained>
              <DataType>
                <Basic>Integer</Basic>
              </DataType>
              <Constraints>
                <MinimalInclusive>1</MinimalInclusive>
                <MaximalInclusive>100000</MaximalInclusive>
              </Constraints>
            </Constrained>
          </DataType>
        </List>
      </DataType>
    </Parameter>
    <Response>
      <Identifier>Method</Identifier>
      <DisplayName>Method</DisplayName>
      <Description>The tap method used (preset name).</Description>
      <DataType>
        <Basic>String</Basic>
      </DataType>
    </Response>
    <Response>
      <Identifier>TotalTaps</Identifier>
      <DisplayName>Total Taps</DisplayName>
      <Description>Taps applied in total, including any extension by the pharmacopoeia rule.</Description>
      <DataType>
        <Basic>Integer</Basic>
      </DataType>
    </Response>
    <Response>
      <Identifier>SampleMass</Identifier>
      <DisplayName>Sample Mass</DisplayName>
      <Description>Mass of the sample in the cylinder [kg].</Description>
      <DataType>
        <DataTypeIdentifier>Mass</DataTypeIdentifier>
      </DataType>
    </Response>
    <Response>
      <Identifier>InitialVolume</Identifier>
      <DisplayName>Initial Volume</DisplayName>
      <Description>Unsettled apparent (bulk) volume V0 before the first tap [m^3].</Description>
      <DataType>
        <DataTypeIdentifier>Volume</DataTypeIdentifier>
      </DataType>
    </Response>
    <Response>
      <Identifier>FinalVolume</Identifier>
      <DisplayName>Final Volume</DisplayName>
      <Description>Final tapped volume Vf [m^3].</Description>
      <DataType>
        <DataTypeIdentifier>Volume</DataTypeIdentifier>
      </DataType>
    </Response>
    <Response>
      <Identifier>BulkDensity</Identifier>
      <DisplayName>Bulk Density</DisplayName>
      <Description>Bulk density m / V0 [kg/m^3].</Description>
      <DataType>
        <DataTypeIdentifier>Density</DataTypeIdentifier>
      </DataType>
    </Response>
    <Response>
      <Identifier>TappedDensity</Identifier>
      <DisplayName>Tapped Density</DisplayName>
      <Description>Tapped density m / Vf [kg/m^3].</Description>
      <DataType>
        <DataTypeIdentifier>Density</DataTypeIdentifier>
      </DataType>
    </Response>
    <Response>
      <Identifier>HausnerRatio</Identifier>
      <DisplayName>Hausner Ratio</DisplayName>
      <Description>Hausner ratio V0 / Vf [1].</Description>
      <DataType>
        <Basic>Real</Basic>
      </DataType>
    </Response>
    <Response>
      <Identifier>CompressibilityIndex</Identifier>
      <DisplayName>Compressibility Index</DisplayName>
      <Description>Compressibility (Carr) index 100 (V0 - Vf) / V0 [%].</Description>
      <DataType>
        <DataTypeIdentifier>Percent</DataTypeIdentifier>
      </DataType>
    </Response>
    <Response>
      <Identifier>FlowCharacter</Identifier>
      <DisplayName>Flow Character</DisplayName>
      <Description>Flow character from the USP &lt;1174&gt; scale (excellent, good, fair, passable, poor, very poor, very,
        very poor).</Description>
      <DataType>
        <Basic>String</Basic>
      </DataType>
    </Response>
    <IntermediateResponse>
      <Identifier>Reading</Identifier>
      <DisplayName>Reading</DisplayName>
      <Description>The volume reading after a tap (tap 0: the poured bed).</Description>
      <DataType>
        <DataTypeIdentifier>Reading</DataTypeIdentifier>
      </DataType>
    </IntermediateResponse>
    <DefinedExecutionErrors>
      <Identifier>InvalidScenario</Identifier>
      <Identifier>InvalidTapSchedule</Identifier>
      <Identifier>TesterBusy</Identifier>
      <Identifier>TestCancelled</Identifier>
      <Identifier>TestFailed</Identifier>
    </DefinedExecutionErrors>
  </Command>
  <Command>
    <Identifier>CancelTapTest</Identifier>
    <DisplayName>Cancel Tap Test</DisplayName>
    <Description>Stop the running test: a pour stops where the grains are, a tap program ends after the taps already
      commanded, with the cylinder at rest. Run Tap Test then ends with the error Test Cancelled and the tester is
      idle.</Description>
    <Observable>No</Observable>
    <DefinedExecutionErrors>
      <Identifier>NoTestRunning</Identifier>
    </DefinedExecutionErrors>
  </Command>
  <Property>
    <Identifier>TesterState</Identifier>
    <DisplayName>Tester State</DisplayName>
    <Description>What the tester does now: Idle, Loading, Pouring, Tapping or Cancelling.</Description>
    <Observable>Yes</Observable>
    <DataType>
      <Constrained>
        <DataType>
          <Basic>String</Basic>
        </DataType>
        <Constraints>
          <Set>
            <Value>Idle</Value>
            <Value>Loading</Value>
            <Value>Pouring</Value>
            <Value>Tapping</Value>
            <Value>Cancelling</Value>
          </Set>
        </Constraints>
      </Constrained>
    </DataType>
  </Property>
  <Property>
    <Identifier>LastReport</Identifier>
    <DisplayName>Last Report</DisplayName>
    <Description>The report of the last test that completed.</Description>
    <Observable>No</Observable>
    <DataType>
      <DataTypeIdentifier>TapReport</DataTypeIdentifier>
    </DataType>
    <DefinedExecutionErrors>
      <Identifier>NoReportYet</Identifier>
    </DefinedExecutionErrors>
  </Property>
  <DefinedExecutionError>
    <Identifier>InvalidScenario</Identifier>
    <DisplayName>Invalid Scenario</DisplayName>
    <Description>The scenario cannot be read or is rejected; the message names the field and the allowed range.</Description>
  </DefinedExecutionError>
  <DefinedExecutionError>
    <Identifier>InvalidTapSchedule</Identifier>
    <DisplayName>Invalid Tap Schedule</DisplayName>
    <Description>The tap schedule is not strictly ascending.</Description>
  </DefinedExecutionError>
  <DefinedExecutionError>
    <Identifier>TesterBusy</Identifier>
    <DisplayName>Tester Busy</DisplayName>
    <Description>A test is running already; wait for it or cancel it.</Description>
  </DefinedExecutionError>
  <DefinedExecutionError>
    <Identifier>TestCancelled</Identifier>
    <DisplayName>Test Cancelled</DisplayName>
    <Description>The test was cancelled before it completed; no report was made.</Description>
  </DefinedExecutionError>
  <DefinedExecutionError>
    <Identifier>TestFailed</Identifier>
    <DisplayName>Test Failed</DisplayName>
    <Description>The instrument failed during the test (pour or tap program); the message says why.</Description>
  </DefinedExecutionError>
  <DefinedExecutionError>
    <Identifier>NoTestRunning</Identifier>
    <DisplayName>No Test Running</DisplayName>
    <Description>There is no test to cancel.</Description>
  </DefinedExecutionError>
  <DefinedExecutionError>
    <Identifier>NoReportYet</Identifier>
    <DisplayName>No Report Yet</DisplayName>
    <Description>No test has completed since the tester started.</Description>
  </DefinedExecutionError>
  <DataTypeDefinition>
    <Identifier>Mass</Identifier>
    <DisplayName>Mass</DisplayName>
    <Description>A mass in kilograms.</Description>
    <DataType>
      <Constrained>
        <DataType>
          <Basic>Real</Basic>
        </DataType>
        <Constraints>
          <Unit>
            <Label>kg</Label>
            <Factor>1</Factor>
            <Offset>0</Offset>
            <UnitComponent>
              <SIUnit>Kilogram</SIUnit>
              <Exponent>1</Exponent>
            </UnitComponent>
          </Unit>
        </Constraints>
      </Constrained>
    </DataType>
  </DataTypeDefinition>
  <DataTypeDefinition>
    <Identifier>Volume</Identifier>
    <DisplayName>Volume</DisplayName>
    <Description>A volume in cubic metres (1 mL = 1e-6 m^3).</Description>
    <DataType>
      <Constrained>
        <DataType>
          <Basic>Real</Basic>
        </DataType>
        <Constraints>
          <Unit>
            <Label>m^3</Label>
            <Factor>1</Factor>
            <Offset>0</Offset>
            <UnitComponent>
              <SIUnit>Meter</SIUnit>
              <Exponent>3</Exponent>
            </UnitComponent>
          </Unit>
        </Constraints>
      </Constrained>
    </DataType>
  </DataTypeDefinition>
  <DataTypeDefinition>
    <Identifier>Density</Identifier>
    <DisplayName>Density</DisplayName>
    <Description>A density in kilograms per cubic metre (1 g/mL = 1000 kg/m^3).</Description>
    <DataType>
      <Constrained>
        <DataType>
          <Basic>Real</Basic>
        </DataType>
        <Constraints>
          <Unit>
            <Label>kg/m^3</Label>
            <Factor>1</Factor>
            <Offset>0</Offset>
            <UnitComponent>
              <SIUnit>Kilogram</SIUnit>
              <Exponent>1</Exponent>
            </UnitComponent>
            <UnitComponent>
              <SIUnit>Meter</SIUnit>
              <Exponent>-3</Exponent>
            </UnitComponent>
          </Unit>
        </Constraints>
      </Constrained>
    </DataType>
  </DataTypeDefinition>
  <DataTypeDefinition>
    <Identifier>Length</Identifier>
    <DisplayName>Length</DisplayName>
    <Description>A length in metres.</Description>
    <DataType>
      <Constrained>
        <DataType>
          <Basic>Real</Basic>
        </DataType>
        <Constraints>
          <Unit>
            <Label>m</Label>
            <Factor>1</Factor>
            <Offset>0</Offset>
            <UnitComponent>
              <SIUnit>Meter</SIUnit>
              <Exponent>1</Exponent>
            </UnitComponent>
          </Unit>
        </Constraints>
      </Constrained>
    </DataType>
  </DataTypeDefinition>
  <DataTypeDefinition>
    <Identifier>Percent</Identifier>
    <DisplayName>Percent</DisplayName>
    <Description>A dimensionless ratio in percent.</Description>
    <DataType>
      <Constrained>
        <DataType>
          <Basic>Real</Basic>
        </DataType>
        <Constraints>
          <Unit>
            <Label>%</Label>
            <Factor>0.01</Factor>
            <Offset>0</Offset>
            <UnitComponent>
              <SIUnit>Dimensionless</SIUnit>
              <Exponent>1</Exponent>
            </UnitComponent>
          </Unit>
        </Constraints>
      </Constrained>
    </DataType>
  </DataTypeDefinition>
  <DataTypeDefinition>
    <Identifier>Reading</Identifier>
    <DisplayName>Reading</DisplayName>
    <Description>One reading of the cylinder after a tap.</Description>
    <DataType>
      <Structure>
        <Element>
          <Identifier>TapIndex</Identifier>
          <DisplayName>Tap Index</DisplayName>
          <Description>Taps completed (0 = the poured, untapped bed).</Description>
          <DataType>
            <Basic>Integer</Basic>
          </DataType>
        </Element>
        <Element>
          <Identifier>TapsPlanned</Identifier>
          <DisplayName>Taps Planned</DisplayName>
          <Description>Taps the program plans so far (the extension rule may add more).</Description>
          <DataType>
            <Basic>Integer</Basic>
          </DataType>
        </Element>
        <Element>
          <Identifier>ApparentDensity</Identifier>
          <DisplayName>Apparent Density</DisplayName>
          <Description>Sample mass / read volume [kg/m^3].</Description>
          <DataType>
            <DataTypeIdentifier>Density</DataTypeIdentifier>
          </DataType>
        </Element>
        <Element>
          <Identifier>PackingFraction</Identifier>
          <DisplayName>Packing Fraction</DisplayName>
          <Description>The same reading as a solid fraction [1].</Description>
          <DataType>
            <Basic>Real</Basic>
          </DataType>
        </Element>
        <Element>
          <Identifier>BedHeight</Identifier>
          <DisplayName>Bed Height</DisplayName>
          <Description>Level of the free surface above the cylinder base [m].</Description>
          <DataType>
            <DataTypeIdentifier>Length</DataTypeIdentifier>
          </DataType>
        </Element>
        <Element>
          <Identifier>SimTime</Identifier>
          <DisplayName>Sim Time</DisplayName>
          <Description>Simulated time of the reading [s].</Description>
          <DataType>
            <Basic>Real</Basic>
          </DataType>
        </Element>
      </Structure>
    </DataType>
  </DataTypeDefinition>
  <DataTypeDefinition>
    <Identifier>TapReport</Identifier>
    <DisplayName>Tap Report</DisplayName>
    <Description>The report a tapped-density tester prints at the end of a test.</Description>
    <DataType>
      <Structure>
        <Element>
          <Identifier>Method</Identifier>
          <DisplayName>Method</DisplayName>
          <Description>The tap method used (preset name).</Description>
          <DataType>
            <Basic>String</Basic>
          </DataType>
        </Element>
        <Element>
          <Identifier>TotalTaps</Identifier>
          <DisplayName>Total Taps</DisplayName>
          <Description>Taps applied in total.</Description>
          <DataType>
            <Basic>Integer</Basic>
          </DataType>
        </Element>
        <Element>
          <Identifier>SampleMass</Identifier>
          <DisplayName>Sample Mass</DisplayName>
          <Description>Sample mass [kg].</Description>
          <DataType>
            <DataTypeIdentifier>Mass</DataTypeIdentifier>
          </DataType>
        </Element>
        <Element>
          <Identifier>InitialVolume</Identifier>
          <DisplayName>Initial Volume</DisplayName>
          <Description>Bulk volume V0 [m^3].</Description>
          <DataType>
            <DataTypeIdentifier>Volume</DataTypeIdentifier>
          </DataType>
        </Element>
        <Element>
          <Identifier>FinalVolume</Identifier>
          <DisplayName>Final Volume</DisplayName>
          <Description>Tapped volume Vf [m^3].</Description>
          <DataType>
            <DataTypeIdentifier>Volume</DataTypeIdentifier>
          </DataType>
        </Element>
        <Element>
          <Identifier>BulkDensity</Identifier>
          <DisplayName>Bulk Density</DisplayName>
          <Description>m / V0 [kg/m^3].</Description>
          <DataType>
            <DataTypeIdentifier>Density</DataTypeIdentifier>
          </DataType>
        </Element>
        <Element>
          <Identifier>TappedDensity</Identifier>
          <DisplayName>Tapped Density</DisplayName>
          <Description>m / Vf [kg/m^3].</Description>
          <DataType>
            <DataTypeIdentifier>Density</DataTypeIdentifier>
          </DataType>
        </Element>
        <Element>
          <Identifier>HausnerRatio</Identifier>
          <DisplayName>Hausner Ratio</DisplayName>
          <Description>V0 / Vf [1].</Description>
          <DataType>
            <Basic>Real</Basic>
          </DataType>
        </Element>
        <Element>
          <Identifier>CompressibilityIndex</Identifier>
          <DisplayName>Compressibility Index</DisplayName>
          <Description>100 (V0 - Vf) / V0 [%].</Description>
          <DataType>
            <DataTypeIdentifier>Percent</DataTypeIdentifier>
          </DataType>
        </Element>
        <Element>
          <Identifier>FlowCharacter</Identifier>
          <DisplayName>Flow Character</DisplayName>
          <Description>USP &lt;1174&gt; flow character.</Description>
          <DataType>
            <Basic>String</Basic>
          </DataType>
        </Element>
      </Structure>
    </DataType>
  </DataTypeDefinition>
</Feature>
