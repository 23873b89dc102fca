<?xml version="1.0" encoding="UTF-8"?>
<!-- Copyright Waterbed developers -->
<component type="desktop-application">
  <id>io.github.waterbed.Waterbed</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>MIT</project_license>
  <name>Waterbed</name>
  <summary>Design narrow-band disturbance-observer Q filters</summary>
  <!-- <developer_name>: appstream 0.16 (Debian 12) does not know the newer <developer> tag. -->
  <developer_name>Waterbed developers</developer_name>
  <description>
    <p>
      Waterbed is a tool for local loop shaping with narrow-band disturbance observers (DOB). It
      designs the Q filter of a narrow-band DOB or pseudo Youla-Kucera loop, shows the
      sensitivity functions with and without the observer, and makes the waterbed effect
      visible: what a deep notch at one frequency costs at the others.
    </p>
    <p>Features:</p>
    <ul>
      <li>Direct Diophantine and multi-Q designs with alpha, beta, detuning and fixed zeros</li>
      <li>Live plots of Q, the sensitivity functions, the waterbed and robust stability, with undo</li>
      <li>Loop analysis: stability, margins, Bode integral, peak amplification and attenuation per band</li>
      <li>Simulation of the adaptive DOB with RLS and output-error adaptation</li>
      <li>Export of the coefficients as JSON, CSV, MATLAB/Octave, Python/SciPy or a C header</li>
      <li>A command line for every computation, usable without a display</li>
    </ul>
    <p>
      Evaluation is done to full precision, so narrow clustered notches stay exact. Waterbed is
      also meant for teaching control: the built-in wafer-stage project reproduces the examples of
      the papers it implements.
    </p>
  </description>
  <launchable type="desktop-id">io.github.waterbed.Waterbed.desktop</launchable>
  <screenshots>
    <screenshot type="default">
      <caption>The design window on the wafer-stage project, notch at 100 Hz</caption>
      <image>https://raw.githubusercontent.com/waterbed/waterbed/main/docs/screenshots/design.png</image>
    </screenshot>
    <screenshot>
      <caption>Simulating the adaptive disturbance observer against an 18 Hz vibration</caption>
      <image>https://raw.githubusercontent.com/waterbed/waterbed/main/docs/screenshots/simulation.png</image>
    </screenshot>
  </screenshots>
  <url type="homepage">https://github.com/waterbed/waterbed</url>
  <url type="bugtracker">https://github.com/waterbed/waterbed/issues</url>
  <categories>
    <category>Science</category>
    <category>Engineering</category>
  </categories>
  <keywords>
    <keyword>control</keyword>
    <keyword>loop shaping</keyword>
    <keyword>notch filter</keyword>
    <keyword>disturbance observer</keyword>
    <keyword>vibration</keyword>
  </keywords>
  <provides>
    <binary>waterbed</binary>
  </provides>
  <requires>
    <display_length compare="ge">768</display_length>
  </requires>
  <supports>
    <control>pointing</control>
    <control>keyboard</control>
  </supports>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-14">
      <description>
        <p>First release: the design window, the command line, exports and the simulator.</p>
      </description>
    </release>
  </releases>
</component>
