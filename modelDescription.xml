<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="OrbitIdentifier"
  guid="{98741a02-1b2a-4fd2-b0a3-11335c168a20}"
  description="Identifies the orbit response of a horizontal rotor on its touchdown bearings (none, combined rub and bouncing, pendulum vibration, full rub) from the rotor displacements"
  version="0.1.0"
  author="touchdown"
  license="MIT OR Apache-2.0"
  generationTool="touchdown fmu-export"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="OrbitIdentifier"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="1"/>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Changes of the reported orbit class"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Steps that cannot be completed"/>
    <Category name="logStatusError" description="Errors (always logged)"/>
    <Category name="logStatusFatal" description="Fatal errors (always logged)"/>
    <Category name="logAll" description="Everything"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="1e-4"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="x" valueReference="0" causality="input" variability="continuous" description="Horizontal displacement of the rotor centre as the sensor reads it (zero at the sensor zero, usually the magnetic centre; the TDB centre is estimated)">
      <Real start="0" unit="m"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="y" valueReference="1" causality="input" variability="continuous" description="Vertical displacement of the rotor centre as the sensor reads it, up positive">
      <Real start="0" unit="m"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="orbit_class" valueReference="10" causality="output" variability="discrete" description="Identified orbit response: 0 no touchdown, 1 combined rub and bouncing, 2 pendulum vibration, 3 full rub; from the short per-sample analyses while the analysis window cannot have seen their evidence (the first contact, repeated impacts, a full rub over the top of the bore, a swing of half a period), else the analyses' class debounced by hysteresis">
      <Integer/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="mean_radius_ratio" valueReference="11" causality="output" variability="discrete" description="Mean radial displacement over the analysis window about the estimated bore centre, divided by the local bore radius (noise corrected)">
      <Real unit="1"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="dominant_frequency" valueReference="12" causality="output" variability="discrete" description="Frequency of the dominant spectral line of x; 0 when no line stands out of the noise">
      <Real unit="Hz"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="whirl_frequency" valueReference="13" causality="output" variability="discrete" description="Signed whirl frequency from the full spectrum of x + i y: positive forward, negative backward; 0 when no whirl line">
      <Real unit="Hz"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="confidence" valueReference="14" causality="output" variability="discrete" description="Confidence in orbit_class, 0 to 1">
      <Real unit="1"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="ready" valueReference="15" causality="output" variability="discrete" description="False until the first analysis window has filled">
      <Boolean/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="raw_class" valueReference="16" causality="output" variability="discrete" description="Class of the latest analysis alone (not debounced)">
      <Integer/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="paper_class" valueReference="17" causality="output" variability="discrete" description="Class by the source paper's rule alone (uncorrected mean radius, then the dominant frequency of x)">
      <Integer/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="horizontal_amplitude_ratio" valueReference="18" causality="output" variability="discrete" description="Horizontal amplitude sqrt(2 var x) divided by the estimated bore radius (noise corrected)">
      <Real unit="1"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="centroid_ratio" valueReference="19" causality="output" variability="discrete" description="Distance of the orbit centre from the estimated bore centre divided by the estimated bore radius">
      <Real unit="1"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="noise_std" valueReference="20" causality="output" variability="discrete" description="Estimated standard deviation of the sensor noise per axis">
      <Real unit="m"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="full_rub_score" valueReference="21" causality="output" variability="discrete" description="Combined vote of the contact cues, -1 to 1: positive full rub, negative pendulum, 0 when not in permanent contact">
      <Real unit="1"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="analyses" valueReference="22" causality="output" variability="discrete" description="Number of analyses (FFT hops) so far">
      <Integer/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="rejected_samples" valueReference="23" causality="output" variability="discrete" description="Samples ignored because x or y was not finite or absurdly large">
      <Integer/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="shortfall" valueReference="24" causality="output" variability="discrete" description="Mean shortfall of the radius below the estimated bore, mean(max(0, 1 - r/R)), noise corrected: 0 in permanent contact, depth times duration of the flights when bouncing">
      <Real unit="1"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="clearance" valueReference="100" causality="parameter" variability="fixed" description="Radial clearance of the touchdown bearing as specified: the prior of the bore estimate and its plausibility reference">
      <Real start="0.25e-3" min="1e-6" max="0.1" unit="m"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="sample_rate" valueReference="101" causality="parameter" variability="fixed" description="Rate at which the identifier samples its inputs, whatever the communication step">
      <Real start="10000" min="10" max="10e6" unit="Hz"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="pendulum_frequency" valueReference="102" causality="parameter" variability="fixed" description="Expected pendulum frequency; 0 derives sqrt(g/clearance)/(2 pi)">
      <Real start="0" min="0" max="1e4" unit="Hz"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="window_len" valueReference="103" causality="parameter" variability="fixed" description="Analysis window, samples; 0 derives three pendulum periods">
      <Integer start="0" min="0" max="1048576"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="hop" valueReference="104" causality="parameter" variability="fixed" description="Samples between analyses; 0 derives window_len/6">
      <Integer start="0" min="0" max="1048576"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="taper" valueReference="105" causality="parameter" variability="fixed" description="Taper before the FFT: 0 rectangular, 1 Hann">
      <Integer start="1" min="0" max="1"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="no_touchdown_ratio" valueReference="106" causality="parameter" variability="fixed" description="Mean radius ratio below which the rotor is taken as centred (no touchdown)">
      <Real start="0.5" min="0" max="1" unit="1"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="contact_ratio" valueReference="107" causality="parameter" variability="fixed" description="Mean radius ratio at and above which the rotor is in permanent contact; between no_touchdown_ratio and this: combined rub and bouncing">
      <Real start="0.96" min="0" max="1.5" unit="1"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="shortfall_ratio" valueReference="115" causality="parameter" variability="fixed" description="Mean radius shortfall ratio above which a rotor whose mean radius is near the clearance is still taken as bouncing (flights hidden by a soft support)">
      <Real start="0.01" min="1e-4" max="1" unit="1"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="split_frequency" valueReference="108" causality="parameter" variability="fixed" description="Frequency separating pendulum (below) from full rub (above); 0 derives twice the pendulum frequency">
      <Real start="0" min="0" max="1e6" unit="Hz"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="amplitude_split" valueReference="109" causality="parameter" variability="fixed" description="Horizontal amplitude ratio separating pendulum (below) from full rub (above)">
      <Real start="0.8660254037844386" min="0" max="2" unit="1"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="centroid_split" valueReference="110" causality="parameter" variability="fixed" description="Orbit-centre ratio below which the orbit is centred (full rub)">
      <Real start="0.236" min="0" max="1" unit="1"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="peak_threshold" valueReference="111" causality="parameter" variability="fixed" description="Power ratio over the noise floor a spectral line must exceed; 0 derives ln(N/1e-3)">
      <Real start="0" min="0" max="1e6" unit="1"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="min_line_amplitude" valueReference="112" causality="parameter" variability="fixed" description="Smallest amplitude of a spectral line that counts; 0 derives 1e-3 clearance">
      <Real start="0" min="0" max="1" unit="m"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="hysteresis" valueReference="113" causality="parameter" variability="fixed" description="Consecutive analyses a new class must win before it is reported">
      <Integer start="2" min="1" max="1000"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="input_interpolation" valueReference="114" causality="parameter" variability="fixed" description="How samples between communication points are formed: 0 hold the inputs of the current communication point, 1 interpolate linearly between the last two communication points (one communication step of delay)">
      <Integer start="0" min="0" max="1"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="bore_centre_x" valueReference="25" causality="output" variability="discrete" description="Horizontal position of the centre of the contact circle (the TDB bore as the journal meets it) in the sensors' frame, estimated from the orbit; 0 while only the prior is known">
      <Real unit="m"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="bore_centre_y" valueReference="26" causality="output" variability="discrete" description="Vertical position of the centre of the contact circle in the sensors' frame, as bore_centre_x">
      <Real unit="m"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="bore_radius" valueReference="27" causality="output" variability="discrete" description="Radius of the contact circle estimated from the orbit (the clearance parameter until contact has been seen), within bore_tolerance of the clearance parameter">
      <Real unit="m"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="bore_quality" valueReference="28" causality="output" variability="discrete" description="Fraction of the contact circle covered by the contact points behind the estimate, 0 to 1 (1 after a full rub, about 0.2 after a pendulum)">
      <Real unit="1"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="bore_valid" valueReference="29" causality="output" variability="discrete" description="True once the bore estimate rests on contact points covering at least 30 degrees of the circle">
      <Boolean/></ScalarVariable>
    <!-- 39 --><ScalarVariable name="texture" valueReference="30" causality="output" variability="discrete" description="RMS residual of the window's own circle fit over its radius, noise corrected: a few per cent in permanent contact, more when the rotor flies between impacts">
      <Real unit="1"/></ScalarVariable>
    <!-- 40 --><ScalarVariable name="envelope_share" valueReference="31" causality="output" variability="discrete" description="Share of the window's samples at the contact circle (radius ratio within the noise band of 1), 0 to 1">
      <Real unit="1"/></ScalarVariable>
    <!-- 41 --><ScalarVariable name="runout_amplitude" valueReference="32" causality="output" variability="discrete" description="Radial amplitude of the sensors' own line above the split frequency (target runout turning with the rotor, or a symmetric 1x ripple of an out-of-round target), 0.5 to 10 % of the clearance, allowed for in the cues; 0 when none">
      <Real unit="m"/></ScalarVariable>
    <!-- 42 --><ScalarVariable name="bore_estimation" valueReference="116" causality="parameter" variability="fixed" description="Estimate the bore geometry (centre and radius of the contact circle) from the orbit and measure every cue against it; false measures against a circle of radius clearance centred on the sensor zero">
      <Boolean start="true"/></ScalarVariable>
    <!-- 43 --><ScalarVariable name="bore_tolerance" valueReference="117" causality="parameter" variability="fixed" description="Plausibility bound of the bore estimate: its radius may differ from clearance, and its centre from the sensor zero, by at most this fraction of clearance">
      <Real start="0.3" min="0.01" max="0.9" unit="1"/></ScalarVariable>
    <!-- 44 --><ScalarVariable name="touchdown" valueReference="33" causality="output" variability="discrete" description="True from the first contact with the estimated bore (the sample that touches when noise-free, a few milliseconds of averaging at SNR 10 dB) until a whole analysis window has passed without contact">
      <Boolean/></ScalarVariable>
    <!-- 45 --><ScalarVariable name="early_decision" valueReference="118" causality="parameter" variability="fixed" description="Let the short analyses report a class before the analysis window confirms it (contact onset, a full rub over the top of the bore, repeated impacts, a swing of half a pendulum period); false reports the analyses' class alone, one window and the debounce after a change">
      <Boolean start="true"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="44"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="44"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
