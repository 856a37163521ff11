<?xml version="1.0"?>
<!--
  A320G: an A320-class airliner written for glide planning (loss-of-thrust
  emergencies). Written from public figures for this project; it is not a copy
  of any other JSBSim model.

  Sources of the numbers:
    - geometry: wing area 1,317 sq ft (122.4 m^2), span 111.3 ft, MAC 13.9 ft,
      wheelbase 12.64 m, main-gear track 7.59 m (public A320 figures);
    - drag polar: OpenAP (TU Delft) A320 k = 0.039, gear dCD0 = 0.017; CD0 set
      to 0.0215 so that (L/D)max = 1 / (2 sqrt(CD0 k)) = 17.25, the paper's g0
      (windmilling engines and trim included in CD0);
    - full-flap drag increment chosen so that gear down + full flaps glides about
      9:1 near 140 KCAS (the paper's dirty ratio);
    - inertia from Roskam's non-dimensional radii of gyration for twin-engine
      transports (Rx 0.25, Ry 0.38, Rz 0.46) at 141,000 lb;
    - stability derivatives: round textbook values for a swept-wing transport.

  Frames: structural frame in inches, x aft from the nose, y right, z up. The
  aerodynamic reference point coincides with the CG (all masses are placed
  there), so the pitching-moment coefficients below are the whole story.

  Controls the project's guidance writes:
    fcs/elevator-cmd-norm  (-1 nose up .. +1 nose down; -1 = 30 deg TE up, +1 = 17 deg TE down)
    fcs/pitch-trim-cmd-norm (added to the elevator command)
    fcs/aileron-cmd-norm   (+1 roll right, 25 deg)
    fcs/rudder-cmd-norm    (+1 = nose left, 30 deg)
    fcs/flap-cmd-norm      (0..1 -> fcs/flap-pos-deg 0..40; full flap = 1.0)
    gear/gear-cmd-norm     (0 up, 1 down -> gear/gear-pos-norm, 5 s)
    fcs/speedbrake-cmd-norm (0..1 -> fcs/speedbrake-pos-norm, 2 s)
    fcs/left-brake-cmd-norm, fcs/right-brake-cmd-norm (0..1)
    fcs/steer-cmd-norm     (nose-wheel steering, +-1 = +-10 deg)
    fcs/throttle-cmd-norm[0], fcs/throttle-cmd-norm[1]
  Control surfaces follow their commands without lag (no actuator model), so
  initial conditions and run_ic-based trims see the commanded deflection.
  Run-time drag knobs (scenarios, damaged aircraft):
    aero/extra-drag-cd     (added to CD, default 0)
    aero/drag-multiplier   (multiplies the whole CD, default 1)

  Contact units: 0 nose gear, 1 left main, 2 right main (BOGEY); 3 tail,
  4 left nacelle, 5 right nacelle, 6 left wingtip, 7 right wingtip,
  8 forward fuselage (airframe points: gear/unit[i]/WOW on 3+ is a strike).
-->
<fdm_config name="A320G" version="2.0" release="BETA">

  <fileheader>
    <author>glide-planning project</author>
    <filecreationdate>2024-01-01</filecreationdate>
    <version>1.0</version>
    <description>A320-class airliner for engine-out glide studies (simple, well-behaved aerodynamics)</description>
  </fileheader>

  <metrics>
    <wingarea unit="FT2"> 1317.0 </wingarea>
    <wingspan unit="FT"> 111.3 </wingspan>
    <chord unit="FT"> 13.9 </chord>
    <htailarea unit="FT2"> 334.0 </htailarea>
    <htailarm unit="FT"> 54.0 </htailarm>
    <vtailarea unit="FT2"> 231.0 </vtailarea>
    <vtailarm unit="FT"> 50.0 </vtailarm>
    <location name="AERORP" unit="IN">
      <x> 700.0 </x> <y> 0.0 </y> <z> 0.0 </z>
    </location>
    <location name="EYEPOINT" unit="IN">
      <x> 100.0 </x> <y> -20.0 </y> <z> 40.0 </z>
    </location>
    <location name="VRP" unit="IN">
      <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z>
    </location>
  </metrics>

  <mass_balance>
    <ixx unit="SLUG*FT2"> 850000.0 </ixx>
    <iyy unit="SLUG*FT2"> 2400000.0 </iyy>
    <izz unit="SLUG*FT2"> 3200000.0 </izz>
    <ixy unit="SLUG*FT2"> 0.0 </ixy>
    <ixz unit="SLUG*FT2"> 0.0 </ixz>
    <iyz unit="SLUG*FT2"> 0.0 </iyz>
    <emptywt unit="LBS"> 90000.0 </emptywt>
    <location name="CG" unit="IN">
      <x> 700.0 </x> <y> 0.0 </y> <z> 0.0 </z>
    </location>
    <!-- pointmass 0: payload; 90,000 + 30,000 + 21,000 fuel = 141,000 lb.
         Change the gross weight with inertia/pointmass-weight-lbs[0]. -->
    <pointmass name="PAYLOAD">
      <weight unit="LBS"> 30000.0 </weight>
      <location unit="IN">
        <x> 700.0 </x> <y> 0.0 </y> <z> 0.0 </z>
      </location>
    </pointmass>
  </mass_balance>

  <!-- Uncompressed main-wheel contact 130 in below the fuselage axis. Sized for
       about 65 t: 92 % of the weight on the mains, about 13 in static stroke on
       the mains and 5 in on the nose (the aircraft sits level); square-law
       (orifice-like) compression damping on the mains. A 6 ft/s touchdown peaks
       near 1.7 g and compresses the mains about 1 ft; nacelles clear the ground by
       32 in with the struts extended, about 19 in at rest. -->
  <ground_reactions>
    <contact type="BOGEY" name="NOSE_GEAR">
      <location unit="IN">
        <x> 242.0 </x> <y> 0.0 </y> <z> -124.0 </z>
      </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.02 </rolling_friction>
      <spring_coeff unit="LBS/FT"> 25000.0 </spring_coeff>
      <damping_coeff unit="LBS/FT/SEC"> 3000.0 </damping_coeff>
      <damping_coeff_rebound unit="LBS/FT/SEC"> 6000.0 </damping_coeff_rebound>
      <max_steer unit="DEG"> 10.0 </max_steer>
      <brake_group> NONE </brake_group>
      <retractable> 1 </retractable>
    </contact>
    <contact type="BOGEY" name="LEFT_MAIN">
      <location unit="IN">
        <x> 740.0 </x> <y> -149.0 </y> <z> -130.0 </z>
      </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.02 </rolling_friction>
      <spring_coeff unit="LBS/FT"> 60000.0 </spring_coeff>
      <damping_coeff type="SQUARE" unit="LBS/FT2/SEC2"> 800.0 </damping_coeff>
      <damping_coeff_rebound unit="LBS/FT/SEC"> 25000.0 </damping_coeff_rebound>
      <max_steer unit="DEG"> 0.0 </max_steer>
      <brake_group> LEFT </brake_group>
      <retractable> 1 </retractable>
    </contact>
    <contact type="BOGEY" name="RIGHT_MAIN">
      <location unit="IN">
        <x> 740.0 </x> <y> 149.0 </y> <z> -130.0 </z>
      </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.02 </rolling_friction>
      <spring_coeff unit="LBS/FT"> 60000.0 </spring_coeff>
      <damping_coeff type="SQUARE" unit="LBS/FT2/SEC2"> 800.0 </damping_coeff>
      <damping_coeff_rebound unit="LBS/FT/SEC"> 25000.0 </damping_coeff_rebound>
      <max_steer unit="DEG"> 0.0 </max_steer>
      <brake_group> RIGHT </brake_group>
      <retractable> 1 </retractable>
    </contact>
    <!-- airframe points: a WOW on any of these is a strike. They are declared as
         non-retractable, non-steering BOGEY contacts with scraping friction
         (rolling friction 0.4): JSBSim 1.3.3 publishes gear/unit[i]/WOW and
         AGL-ft only for BOGEY contacts, not for STRUCTURE ones. -->
    <contact type="BOGEY" name="TAIL">
      <location unit="IN">
        <x> 1300.0 </x> <y> 0.0 </y> <z> -10.0 </z>
      </location>
      <static_friction> 0.5 </static_friction>
      <dynamic_friction> 0.4 </dynamic_friction>
      <rolling_friction> 0.4 </rolling_friction>
      <spring_coeff unit="LBS/FT"> 200000.0 </spring_coeff>
      <damping_coeff unit="LBS/FT/SEC"> 40000.0 </damping_coeff>
      <max_steer unit="DEG"> 0.0 </max_steer>
      <brake_group> NONE </brake_group>
      <retractable> 0 </retractable>
    </contact>
    <contact type="BOGEY" name="LEFT_NACELLE">
      <location unit="IN">
        <x> 600.0 </x> <y> -226.0 </y> <z> -98.0 </z>
      </location>
      <static_friction> 0.5 </static_friction>
      <dynamic_friction> 0.4 </dynamic_friction>
      <rolling_friction> 0.4 </rolling_friction>
      <spring_coeff unit="LBS/FT"> 200000.0 </spring_coeff>
      <damping_coeff unit="LBS/FT/SEC"> 40000.0 </damping_coeff>
      <max_steer unit="DEG"> 0.0 </max_steer>
      <brake_group> NONE </brake_group>
      <retractable> 0 </retractable>
    </contact>
    <contact type="BOGEY" name="RIGHT_NACELLE">
      <location unit="IN">
        <x> 600.0 </x> <y> 226.0 </y> <z> -98.0 </z>
      </location>
      <static_friction> 0.5 </static_friction>
      <dynamic_friction> 0.4 </dynamic_friction>
      <rolling_friction> 0.4 </rolling_friction>
      <spring_coeff unit="LBS/FT"> 200000.0 </spring_coeff>
      <damping_coeff unit="LBS/FT/SEC"> 40000.0 </damping_coeff>
      <max_steer unit="DEG"> 0.0 </max_steer>
      <brake_group> NONE </brake_group>
      <retractable> 0 </retractable>
    </contact>
    <contact type="BOGEY" name="LEFT_WINGTIP">
      <location unit="IN">
        <x> 820.0 </x> <y> -668.0 </y> <z> 20.0 </z>
      </location>
      <static_friction> 0.5 </static_friction>
      <dynamic_friction> 0.4 </dynamic_friction>
      <rolling_friction> 0.4 </rolling_friction>
      <spring_coeff unit="LBS/FT"> 100000.0 </spring_coeff>
      <damping_coeff unit="LBS/FT/SEC"> 20000.0 </damping_coeff>
      <max_steer unit="DEG"> 0.0 </max_steer>
      <brake_group> NONE </brake_group>
      <retractable> 0 </retractable>
    </contact>
    <contact type="BOGEY" name="RIGHT_WINGTIP">
      <location unit="IN">
        <x> 820.0 </x> <y> 668.0 </y> <z> 20.0 </z>
      </location>
      <static_friction> 0.5 </static_friction>
      <dynamic_friction> 0.4 </dynamic_friction>
      <rolling_friction> 0.4 </rolling_friction>
      <spring_coeff unit="LBS/FT"> 100000.0 </spring_coeff>
      <damping_coeff unit="LBS/FT/SEC"> 20000.0 </damping_coeff>
      <max_steer unit="DEG"> 0.0 </max_steer>
      <brake_group> NONE </brake_group>
      <retractable> 0 </retractable>
    </contact>
    <contact type="BOGEY" name="FORWARD_FUSELAGE">
      <location unit="IN">
        <x> 120.0 </x> <y> 0.0 </y> <z> -70.0 </z>
      </location>
      <static_friction> 0.5 </static_friction>
      <dynamic_friction> 0.4 </dynamic_friction>
      <rolling_friction> 0.4 </rolling_friction>
      <spring_coeff unit="LBS/FT"> 200000.0 </spring_coeff>
      <damping_coeff unit="LBS/FT/SEC"> 40000.0 </damping_coeff>
      <max_steer unit="DEG"> 0.0 </max_steer>
      <brake_group> NONE </brake_group>
      <retractable> 0 </retractable>
    </contact>
  </ground_reactions>

  <propulsion>
    <engine file="CFM56_5">
      <feed>0</feed>
      <thruster file="direct">
        <location unit="IN">
          <x> 600.0 </x> <y> -226.0 </y> <z> -55.0 </z>
        </location>
        <orient unit="DEG">
          <roll> 0.0 </roll> <pitch> 0.0 </pitch> <yaw> 0.0 </yaw>
        </orient>
      </thruster>
    </engine>
    <engine file="CFM56_5">
      <feed>1</feed>
      <thruster file="direct">
        <location unit="IN">
          <x> 600.0 </x> <y> 226.0 </y> <z> -55.0 </z>
        </location>
        <orient unit="DEG">
          <roll> 0.0 </roll> <pitch> 0.0 </pitch> <yaw> 0.0 </yaw>
        </orient>
      </thruster>
    </engine>
    <!-- wing tanks, placed symmetrically at the CG so fuel burn does not move it -->
    <tank type="FUEL">
      <location unit="IN">
        <x> 700.0 </x> <y> -100.0 </y> <z> 0.0 </z>
      </location>
      <capacity unit="LBS"> 30000.0 </capacity>
      <contents unit="LBS"> 10500.0 </contents>
    </tank>
    <tank type="FUEL">
      <location unit="IN">
        <x> 700.0 </x> <y> 100.0 </y> <z> 0.0 </z>
      </location>
      <capacity unit="LBS"> 30000.0 </capacity>
      <contents unit="LBS"> 10500.0 </contents>
    </tank>
  </propulsion>

  <flight_control name="A320G FCS">
    <!-- run-time drag knobs for scenarios -->
    <property value="0.0">aero/extra-drag-cd</property>
    <property value="1.0">aero/drag-multiplier</property>

    <channel name="Pitch">
      <summer name="fcs/pitch-cmd-sum">
        <input>fcs/elevator-cmd-norm</input>
        <input>fcs/pitch-trim-cmd-norm</input>
        <clipto> <min>-1</min> <max>1</max> </clipto>
      </summer>
      <aerosurface_scale name="fcs/elevator-control">
        <input>fcs/pitch-cmd-sum</input>
        <range> <min>-0.5236</min> <max>0.2967</max> </range>
        <output>fcs/elevator-pos-rad</output>
      </aerosurface_scale>
      <pure_gain name="fcs/elevator-pos-deg">
        <input>fcs/elevator-pos-rad</input>
        <gain>57.29578</gain>
      </pure_gain>
    </channel>

    <channel name="Roll">
      <summer name="fcs/roll-cmd-sum">
        <input>fcs/aileron-cmd-norm</input>
        <input>fcs/roll-trim-cmd-norm</input>
        <clipto> <min>-1</min> <max>1</max> </clipto>
      </summer>
      <aerosurface_scale name="fcs/aileron-control">
        <input>fcs/roll-cmd-sum</input>
        <range> <min>-0.4363</min> <max>0.4363</max> </range>
        <output>fcs/left-aileron-pos-rad</output>
      </aerosurface_scale>
      <pure_gain name="fcs/right-aileron">
        <input>fcs/left-aileron-pos-rad</input>
        <gain>-1.0</gain>
        <output>fcs/right-aileron-pos-rad</output>
      </pure_gain>
    </channel>

    <channel name="Yaw">
      <summer name="fcs/yaw-cmd-sum">
        <input>fcs/rudder-cmd-norm</input>
        <input>fcs/yaw-trim-cmd-norm</input>
        <clipto> <min>-1</min> <max>1</max> </clipto>
      </summer>
      <aerosurface_scale name="fcs/rudder-control">
        <input>fcs/yaw-cmd-sum</input>
        <range> <min>-0.5236</min> <max>0.5236</max> </range>
        <output>fcs/rudder-pos-rad</output>
      </aerosurface_scale>
    </channel>

    <channel name="Flaps">
      <!-- 0..1 scales to 0..40 deg: 0.25 = 10 deg, 0.375 = 15, 0.5 = 20, 1 = 40 (full) -->
      <kinematic name="fcs/flap-control">
        <input>fcs/flap-cmd-norm</input>
        <traverse>
          <setting> <position> 0.0 </position> <time> 0.0 </time> </setting>
          <setting> <position> 10.0 </position> <time> 6.0 </time> </setting>
          <setting> <position> 15.0 </position> <time> 4.0 </time> </setting>
          <setting> <position> 20.0 </position> <time> 4.0 </time> </setting>
          <setting> <position> 40.0 </position> <time> 10.0 </time> </setting>
        </traverse>
        <output>fcs/flap-pos-deg</output>
      </kinematic>
      <pure_gain name="fcs/flap-normalizer">
        <input>fcs/flap-pos-deg</input>
        <gain>0.025</gain>
        <output>fcs/flap-pos-norm</output>
      </pure_gain>
    </channel>

    <channel name="Speedbrake">
      <kinematic name="fcs/speedbrake-control">
        <input>fcs/speedbrake-cmd-norm</input>
        <traverse>
          <setting> <position> 0.0 </position> <time> 0.0 </time> </setting>
          <setting> <position> 1.0 </position> <time> 2.0 </time> </setting>
        </traverse>
        <output>fcs/speedbrake-pos-norm</output>
      </kinematic>
    </channel>

    <channel name="Landing Gear">
      <kinematic name="gear/gear-control">
        <input>gear/gear-cmd-norm</input>
        <traverse>
          <setting> <position> 0.0 </position> <time> 0.0 </time> </setting>
          <setting> <position> 1.0 </position> <time> 5.0 </time> </setting>
        </traverse>
        <output>gear/gear-pos-norm</output>
      </kinematic>
    </channel>
  </flight_control>

  <aerodynamics>

    <!-- Total lift coefficient, shared by the lift and the induced drag. -->
    <function name="aero/cl-total">
      <description>CL = CL(alpha, slats) + flap increment</description>
      <sum>
        <table>
          <independentVar lookup="row">aero/alpha-rad</independentVar>
          <independentVar lookup="column">fcs/flap-pos-deg</independentVar>
          <!-- 0.25 + 5.0 alpha up to 12 deg. Clean: CLmax 1.55 at 16 deg.
               Slats out (flaps 10 and more): stall delayed to 19.5 deg, 1.78. -->
          <tableData>
                     0.0     10.0    40.0
            -0.50   -0.95   -0.95   -0.95
            -0.20   -0.75   -0.75   -0.75
            -0.14   -0.45   -0.45   -0.45
             0.00    0.25    0.25    0.25
             0.21    1.30    1.30    1.30
             0.245   1.46    1.475   1.475
             0.28    1.55    1.65    1.65
             0.31    1.50    1.76    1.76
             0.34    1.35    1.78    1.78
             0.37    1.22    1.65    1.65
             0.50    1.05    1.15    1.15
             0.80    0.90    0.90    0.90
             1.57    0.00    0.00    0.00
          </tableData>
        </table>
        <table>
          <independentVar lookup="row">fcs/flap-pos-deg</independentVar>
          <tableData>
             0.0   0.00
            10.0   0.35
            15.0   0.50
            20.0   0.62
            40.0   1.00
          </tableData>
        </table>
      </sum>
    </function>

    <function name="aero/cd-total">
      <description>CD = (CD0 + k CL^2 + gear + flaps + speedbrake + extra) * multiplier</description>
      <product>
        <property>aero/drag-multiplier</property>
        <sum>
          <value> 0.0215 </value>
          <product>
            <value> 0.039 </value>
            <property>aero/cl-total</property>
            <property>aero/cl-total</property>
          </product>
          <product>
            <value> 0.017 </value>
            <property>gear/gear-pos-norm</property>
          </product>
          <table>
            <independentVar lookup="row">fcs/flap-pos-deg</independentVar>
            <tableData>
               0.0   0.000
              10.0   0.004
              15.0   0.008
              20.0   0.013
              40.0   0.040
            </tableData>
          </table>
          <product>
            <value> 0.030 </value>
            <property>fcs/speedbrake-pos-norm</property>
          </product>
          <property>aero/extra-drag-cd</property>
        </sum>
      </product>
    </function>

    <axis name="DRAG">
      <function name="aero/force/D_total">
        <description>Drag</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/cd-total</property>
        </product>
      </function>
    </axis>

    <axis name="SIDE">
      <function name="aero/force/Y_beta">
        <description>Side force due to sideslip</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/beta-rad</property>
          <value> -0.90 </value>
        </product>
      </function>
      <function name="aero/force/Y_dr">
        <description>Side force due to rudder</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>fcs/rudder-pos-rad</property>
          <value> 0.25 </value>
        </product>
      </function>
    </axis>

    <axis name="LIFT">
      <function name="aero/force/L_total">
        <description>Lift</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/cl-total</property>
        </product>
      </function>
    </axis>

    <axis name="ROLL">
      <function name="aero/moment/Roll_beta">
        <description>Roll moment due to sideslip (dihedral effect)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/beta-rad</property>
          <value> -0.10 </value>
        </product>
      </function>
      <function name="aero/moment/Roll_p">
        <description>Roll damping</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property>
          <value> -0.45 </value>
        </product>
      </function>
      <function name="aero/moment/Roll_r">
        <description>Roll moment due to yaw rate</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property>
          <value> 0.12 </value>
        </product>
      </function>
      <function name="aero/moment/Roll_da">
        <description>Roll moment due to ailerons (and roll spoilers)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/left-aileron-pos-rad</property>
          <value> 0.08 </value>
        </product>
      </function>
      <function name="aero/moment/Roll_dr">
        <description>Roll moment due to rudder</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/rudder-pos-rad</property>
          <value> 0.01 </value>
        </product>
      </function>
    </axis>

    <axis name="PITCH">
      <function name="aero/moment/Pitch_0">
        <description>Pitch moment at zero alpha</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <value> 0.05 </value>
        </product>
      </function>
      <function name="aero/moment/Pitch_alpha">
        <description>Static stability</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>aero/alpha-rad</property>
          <value> -1.0 </value>
        </product>
      </function>
      <function name="aero/moment/Pitch_q">
        <description>Pitch damping</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>aero/ci2vel</property>
          <property>velocities/q-aero-rad_sec</property>
          <value> -20.0 </value>
        </product>
      </function>
      <function name="aero/moment/Pitch_alphadot">
        <description>Pitch moment due to alpha rate</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>aero/ci2vel</property>
          <property>aero/alphadot-rad_sec</property>
          <value> -6.0 </value>
        </product>
      </function>
      <function name="aero/moment/Pitch_de">
        <description>Pitch moment due to elevator</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>fcs/elevator-pos-rad</property>
          <value> -1.4 </value>
        </product>
      </function>
      <function name="aero/moment/Pitch_flap">
        <description>Pitch moment due to flaps (nose down)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>fcs/flap-pos-deg</property>
          <value> -0.0025 </value>
        </product>
      </function>
    </axis>

    <axis name="YAW">
      <function name="aero/moment/Yaw_beta">
        <description>Directional stability</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/beta-rad</property>
          <value> 0.12 </value>
        </product>
      </function>
      <function name="aero/moment/Yaw_r">
        <description>Yaw damping</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property>
          <value> -0.25 </value>
        </product>
      </function>
      <function name="aero/moment/Yaw_p">
        <description>Yaw moment due to roll rate</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property>
          <value> -0.03 </value>
        </product>
      </function>
      <function name="aero/moment/Yaw_da">
        <description>Adverse yaw due to ailerons</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/left-aileron-pos-rad</property>
          <value> -0.008 </value>
        </product>
      </function>
      <function name="aero/moment/Yaw_dr">
        <description>Yaw moment due to rudder</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/rudder-pos-rad</property>
          <value> -0.12 </value>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
