-- Test outputs: curves as CSV, plots as PNG made by gnuplot, and a short text report,
-- all written atomically. gnuplot (Debian's gnuplot-nox) is used because it is a small,
-- long-kept program driven by a text script, with no Python stack to install; the
-- script that made each plot is kept beside it (.gp; its first line says how to rerun it), so
-- a plot can be restyled by hand.
local files = require "talus.files"
local report = {}

-- Writes columns {name = {values}} in the order of `names` as CSV. Returns the path.
function report.csv(path, names, columns)
  local n = #columns[names[1]]
  local lines = { table.concat(names, ",") }
  for i = 1, n do
    local row = {}
    for k, name in ipairs(names) do row[k] = string.format("%.10g", columns[name][i]) end
    lines[#lines + 1] = table.concat(row, ",")
  end
  return files.write_atomic(path, table.concat(lines, "\n") .. "\n", "lab")
end

local function has_gnuplot()
  local ok = os.execute("command -v gnuplot >/dev/null 2>&1")
  return ok == true or ok == 0
end

-- Plots y columns against an x column of a CSV written by report.csv. series:
-- {{x = name, y = name, title = text, scale_x = 1, scale_y = 1}, ...}. Returns the PNG
-- path, or nil and the reason when gnuplot is missing or fails.
function report.plot(png, csv, names, series, opts)
  if not has_gnuplot() then return nil, "gnuplot is not installed (apt-get install gnuplot-nox)" end
  local col = {}
  for i, n in ipairs(names) do col[n] = i end
  local plots = {}
  for _, s in ipairs(series) do
    plots[#plots + 1] = string.format("'%s' using ($%d*%g):($%d*%g) with lines lw 2 title '%s'", csv, col[s.x],
      s.scale_x or 1, col[s.y], s.scale_y or 1, s.title or s.y)
  end
  local tmp = png .. ".tmp.png"
  local script = table.concat({
    string.format("# gnuplot -e \"set output '%s'\" %s", png, png:gsub("%.png$", "") .. ".gp"),
    "set terminal pngcairo size 900,600 font ',11'",
    "set datafile separator ','",
    "set key bottom right",
    "set grid",
    string.format("set xlabel '%s'", opts.xlabel or ""),
    string.format("set ylabel '%s'", opts.ylabel or ""),
    string.format("set title '%s'", opts.title or ""),
    "plot " .. table.concat(plots, ", \\\n     "),
  }, "\n") .. "\n"
  local gp = png:gsub("%.png$", "") .. ".gp"
  files.write_atomic(gp, script, "lab")
  local ok = os.execute(string.format("gnuplot -e \"set output '%s'\" '%s' 2>/dev/null", tmp, gp))
  if not (ok == true or ok == 0) then os.remove(tmp); return nil, "gnuplot failed on " .. gp end
  os.rename(tmp, png)
  return png
end

-- A text report: lines of "key: value".
function report.text(path, title, rows)
  local lines = { title, string.rep("=", #title) }
  for _, r in ipairs(rows) do lines[#lines + 1] = string.format("%-28s %s", r[1] .. ":", r[2]) end
  return files.write_atomic(path, table.concat(lines, "\n") .. "\n", "lab")
end

-- The files of one test: prefix.csv (columns of r.curve), prefix.png (the series of
-- o.series against o.xlabel, o.ylabel) and prefix.txt (o.rows, then how the test stopped,
-- its cracks and the plot). Returns {csv, png, txt}.
function report.test_files(prefix, r, o)
  local files = { csv = report.csv(prefix .. ".csv", o.columns, r.curve) }
  local png, why = report.plot(prefix .. ".png", files.csv, o.columns, o.series,
                               { xlabel = o.xlabel, ylabel = o.ylabel, title = o.label })
  files.png = png
  local rows = {}
  for i, row in ipairs(o.rows) do rows[i] = row end
  rows[#rows + 1] = { "stopped", string.format("%s after %d steps", r.stopped, r.steps) }
  rows[#rows + 1] = { "cracks", string.format("%d (tension %d, shear %d)", r.cracks.total, r.cracks.tension,
                                              r.cracks.shear) }
  rows[#rows + 1] = { "plot", png or why }
  files.txt = report.text(prefix .. ".txt", o.label, rows)
  return files
end

return report
