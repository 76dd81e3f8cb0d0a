package Tables "A stand-in for the interface of the MSL table blocks (ModelicaStandardTables), written for the tests: the external objects and functions the embedded compiler writes as expressions"
  class TimeTable "External object of a time table"
    extends ExternalObject;
    function constructor "The table (rumoca evaluates it at build time)"
      input String tableName "table name (no file tables here)";
      input String fileName "file name";
      input Real table[:, :] "rows: time, values";
      input Real startTime "scaled start time";
      input Integer columns[:] "table columns of the outputs";
      input Integer smoothness "1 linear, 3 constant";
      input Integer extrapolation "1 hold, 2 last two points, 3 periodic, 4 none";
      input Real shiftTime "scaled shift of the time column";
      input Integer timeEvents "1 always";
      input Boolean verboseRead "no message";
      input String delimiter "CSV delimiter";
      input Integer nHeaderLines "CSV header lines";
      output TimeTable tableID "the object";
    external "C" tableID = ModelicaStandardTables_CombiTimeTable_init3(fileName, tableName, table, size(table, 1), size(table, 2), startTime, columns, size(columns, 1), smoothness, extrapolation, shiftTime, timeEvents, verboseRead, delimiter, nHeaderLines);
    end constructor;
    function destructor "Frees the object"
      input TimeTable tableID "the object";
    external "C" ModelicaStandardTables_CombiTimeTable_close(tableID);
    end destructor;
  end TimeTable;

  class Table1D "External object of a table y(u)"
    extends ExternalObject;
    function constructor "The table (rumoca evaluates it at build time)"
      input String tableName "table name";
      input String fileName "file name";
      input Real table[:, :] "rows: u, values";
      input Integer columns[:] "table columns of the outputs";
      input Integer smoothness "1 linear, 3 constant";
      input Integer extrapolation "1 hold, 2 last two points, 3 periodic, 4 none";
      input Boolean verboseRead "no message";
      input String delimiter "CSV delimiter";
      input Integer nHeaderLines "CSV header lines";
      output Table1D tableID "the object";
    external "C" tableID = ModelicaStandardTables_CombiTable1D_init3(fileName, tableName, table, size(table, 1), size(table, 2), columns, size(columns, 1), smoothness, extrapolation, verboseRead, delimiter, nHeaderLines);
    end constructor;
    function destructor "Frees the object"
      input Table1D tableID "the object";
    external "C" ModelicaStandardTables_CombiTable1D_close(tableID);
    end destructor;
  end Table1D;

  function timeValue "Output icol of a time table at the scaled time t"
    input TimeTable tableID "the table";
    input Integer icol "output index";
    input Real t "scaled time";
    input Real nextTimeEvent "next time event";
    input Real preNextTimeEvent "its pre value";
    output Real y "value";
  external "C" y = ModelicaStandardTables_CombiTimeTable_getValue(tableID, icol, t, nextTimeEvent, preNextTimeEvent);
  end timeValue;

  function timeMin "First time of a time table"
    input TimeTable tableID "the table";
    output Real tMin "first abscissa";
  external "C" tMin = ModelicaStandardTables_CombiTimeTable_minimumTime(tableID);
  end timeMin;

  function value1D "Output icol of a table at u"
    input Table1D tableID "the table";
    input Integer icol "output index";
    input Real u "argument";
    output Real y "value";
  external "C" y = ModelicaStandardTables_CombiTable1D_getValue(tableID, icol, u);
  end value1D;

  block TimeSource "y[i] = offset + the table at (time/timeScale - shiftTime), 0 before startTime"
    parameter Real table[:, :] "rows: time, values";
    parameter Integer columns[:] = 2:size(table, 2) "table columns of the outputs";
    parameter Integer smoothness = 1 "1 linear, 3 constant";
    parameter Integer extrapolation = 2 "1 hold, 2 last two points, 3 periodic, 4 none";
    parameter Real timeScale(unit = "s") = 1 "time scale of the first column";
    parameter Real startTime(unit = "s") = 0 "output = offset before";
    parameter Real shiftTime(unit = "s") = startTime "shift of the first column";
    parameter Real offset = 0 "output offset";
    final parameter Real tMin(unit = "s") = timeMin(tableID)*timeScale "first time of the table";
    Real y[size(columns, 1)] "outputs";
  protected
    parameter TimeTable tableID = TimeTable("NoName", "NoName", table, startTime/timeScale, columns, smoothness, extrapolation, shiftTime/timeScale, 1, false, ",", 0) "the table object";
  equation
    for i in 1:size(columns, 1) loop
      y[i] = offset + timeValue(tableID, i, time/timeScale, 1e60, 1e60);
    end for;
  end TimeSource;

  block Lookup "y = the table at u"
    parameter Real table[:, :] "rows: u, values";
    parameter Integer smoothness = 1 "1 linear, 3 constant";
    parameter Integer extrapolation = 2 "1 hold, 2 last two points, 3 periodic, 4 none";
    input Real u "argument";
    Real y "value";
  protected
    parameter Table1D tableID = Table1D("NoName", "NoName", table, {2}, smoothness, extrapolation, false, ",", 0) "the table object";
  equation
    y = value1D(tableID, 1, u);
  end Lookup;

  model TimeTables "one table, every extrapolation; constant segments from startTime; a jump"
    parameter Real rows[4, 3] = [0, 0, 1; 1, 2, 0; 2, 1, 4; 3, 3, 2] "time, two columns";
    TimeSource hold(table = rows, extrapolation = 1) "linear, hold";
    TimeSource lastTwo(table = rows, extrapolation = 2, offset = 0.5) "linear, last two points";
    TimeSource periodic(table = rows, extrapolation = 3, timeScale = 0.5) "linear, periodic, time scaled";
    TimeSource steps(table = rows, smoothness = 3, extrapolation = 1, startTime = 0.5, columns = {3}) "constant segments from 0.5 s";
    TimeSource jump(table = [0, 0; 1, 1; 1, 3; 2, 3], extrapolation = 1, shiftTime = 0.25) "a jump at 1.25 s";
    Real sSteps(start = 0, fixed = true) "integral of steps.y[1]";
    Real sJump(start = 0, fixed = true) "integral of jump.y[1]";
  equation
    der(sSteps) = steps.y[1];
    der(sJump) = jump.y[1];
  end TimeTables;

  model Lookups "y(u) tables over u = 3 t - 1, and der() of a table output"
    parameter Real rows[4, 2] = [0, 0; 1, 2; 2, 1; 3, 3] "u, value";
    Lookup linear(table = rows, u = 3*time - 1) "linear, last two points";
    Lookup steps(table = rows, smoothness = 3, extrapolation = 1, u = 3*time - 1) "constant, hold";
    Lookup periodic(table = rows, extrapolation = 3, u = 3*time - 1) "linear, periodic";
    Real slope "der(linear.y) = 3 dy/du";
  equation
    slope = der(linear.y);
  end Lookups;

  model OutOfRange "NoExtrapolation: u = 3 t leaves [0, 3] at t = 1"
    Lookup tab(table = [0, 0; 1, 2; 2, 1; 3, 3], extrapolation = 4, u = 3*time) "no extrapolation";
  end OutOfRange;

  model Akima "smoothness 2 (ContinuousDerivative): refused"
    Lookup tab(table = [0, 0; 1, 2; 2, 1; 3, 3], smoothness = 2, u = time) "Akima";
  end Akima;
end Tables;
