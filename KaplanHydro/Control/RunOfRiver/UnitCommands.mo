within KaplanHydro.Control.RunOfRiver;
function UnitCommands "Run commands or flow set-points of the units from the number in service and the odd unit's share"
  input Real available[:] "1 for each unit that can run, 0 for one that cannot";
  input Integer k "Units in service";
  input Real f "Share of the flow of the last unit in service";
  input KaplanHydro.Units.VolumeFlowRate Q "Flow the units are to pass";
  input Boolean flows = false "= true: the flow set-points [m3/s]; false: the run commands (1 or 0)";
  output Real y[size(available, 1)] "Run command or flow set-point of each unit";
protected
  Integer rank "Position of the unit among the available ones";
algorithm
  rank := 0;
  for i in 1:size(available, 1) loop
    if available[i] > 0.5 then
      rank := rank + 1;
    end if;
    if not flows then
      y[i] := if available[i] > 0.5 and rank <= k then 1 else 0;
    else
      y[i] := if k < 1 then 0 elseif rank == k or k == 1 then f*Q else (1 - f)/(k - 1)*Q;
    end if;
  end for;
  annotation (Documentation(info="<html>
<p>The k units in service are the first k available ones in index order: unit i is in service when it is
available and its position among the available units (its rank) is at most k. With <code>flows = true</code> the
function returns each unit's flow set-point instead: the unit of rank k gets f&middot;Q, the others
(1 &minus; f)/(k &minus; 1)&middot;Q each (all of Q for k = 1, nothing for k = 0); units that are not in service get a
set-point too, which they ignore while stopped. One function with one output, so that every back end of the library
can call it (see <a href=\"modelica://KaplanHydro.Control.RunOfRiver.Dispatcher\">Dispatcher</a>).</p>
</html>"));
end UnitCommands;
