-- What the side-by-side benchmarks (bench/granular_peers.lua, bench/bonded_peers.lua)
-- share: finding a peer's command, the Python decks' common lines, running a deck under
-- GNU time and reading its RESULT line, and the results table's stamp.
local peers = {}

function peers.has(cmd)
  local ok = os.execute("command -v " .. cmd .. " >/dev/null 2>&1")
  return ok == true or ok == 0
end

-- The lines of a deck: the lists given, one after the other, as one text.
function peers.deck_text(...)
  local out = {}
  for _, part in ipairs{ ... } do table.move(part, 1, #part, #out + 1, out) end
  return table.concat(out, "\n") .. "\n"
end

-- The numbers of a RESULT line's fields (an unreadable one, e.g. "nan", is an error that
-- names the code, rather than a silent shift of the later fields).
function peers.numbers(fields, code)
  local values = {}
  for x in fields:gmatch("%S+") do
    values[#values + 1] = tonumber(x) or error("bench: " .. code .. " reported '" .. x .. "' for a number", 2)
  end
  return values
end

-- Runs a deck (`command`, `processes` processes) under GNU time and reads the line
-- "RESULT <code> <n> <rate> <value>...". Returns the rate (particle-steps/s), the bytes
-- per particle (the largest process's resident set times the process count: each holds
-- its share of the particles) and the values after the rate.
function peers.run_deck(code, command, processes, n)
  local out = io.popen("/usr/bin/time -f 'MAXRSS %M' " .. command .. " 2>&1"):read("a")
  local rest = out:match("RESULT " .. code .. " %d+ ([^\n]+)")
  if not rest then error("bench: " .. code .. " failed:\n" .. out) end
  local values = peers.numbers(rest, code)
  local rss = tonumber(out:match("MAXRSS (%d+)")) or 0
  return table.remove(values, 1), 1024 * rss * processes / n, values
end

-- Runs `script` in a child Talus (a process of its own, so that its peak memory is its
-- own) with `args`, `only=talus` and `threads`, and reads its line
-- "RESULT talus <threads> <n> <rate> <bytes per particle> <value>...". Returns the rate,
-- the bytes and the values.
function peers.run_talus(executable, script, args, threads)
  local out = io.popen(string.format("%s run %s only=talus threads=%d %s --threads %d", executable, script, threads,
    args, threads)):read("a")
  local rest = out:match("RESULT talus %d+ %d+ ([^\n]+)")
  if not rest then error("bench: Talus failed:\n" .. out) end
  local values = peers.numbers(rest, "talus")
  local rate, bytes = table.remove(values, 1), table.remove(values, 1)
  return rate, bytes, values
end

-- Date, commit and machine for a results table; the path of a new table,
-- bench/results/<date>T<hhmmss>-<name>.csv (UTC; to the second, so that a later run never
-- replaces an earlier one's file: by the minute, two short runs shared one name).
function peers.stamp()
  return os.date("!%Y-%m-%d"), (io.popen("git rev-parse --short HEAD 2>/dev/null"):read("l")) or "unknown",
    (io.popen("uname -n -m 2>/dev/null"):read("l")) or "unknown"
end
function peers.results_path(name)
  os.execute("mkdir -p bench/results")
  return string.format("bench/results/%s-%s.csv", os.date("!%Y-%m-%dT%H%M%S"), name)
end

return peers
