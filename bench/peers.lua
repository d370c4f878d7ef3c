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

-- Runs each code at 1 and 2 threads `rounds` times. A round runs every code at one
-- thread, then every code at two, so that Talus and each peer run minutes apart at most:
-- this machine's speed drifts by up to 1.5x over minutes, and one run of each, far apart,
-- has put the same two codes at 1.08x and 0.75x of each other. run(code, threads) returns
-- the rate, the bytes per particle and the physics values. Returns one row per code and
-- thread count: its rates in round order, their median (`rate`) and best, the largest
-- bytes, and the values of its first run (`log(row, rate, bytes, values)` prints a run).
function peers.rounds(rounds, codes, run, log)
  if math.type(rounds) ~= "integer" or rounds < 1 then error("bench: rounds must be a whole number >= 1", 0) end
  local rows, order = {}, {}
  for round = 1, rounds do
    for _, threads in ipairs{ 1, 2 } do
      for code in codes:gmatch("[^,]+") do
        local key = code .. "/" .. threads
        local rate, bytes, values = run(code, threads)
        local row = rows[key]
        if not row then
          row = { code = code, threads = threads, rates = {}, bytes = 0, values = values }
          rows[key], order[#order + 1] = row, key
        end
        row.rates[round] = rate
        row.bytes = math.max(row.bytes, bytes)
        log(row, rate, bytes, values)
      end
    end
  end
  local out = {}
  for _, key in ipairs(order) do
    local row = rows[key]
    row.rate, row.best = peers.median(row.rates), math.max(table.unpack(row.rates))
    out[#out + 1] = row
  end
  return out
end

function peers.median(xs)
  local s = { table.unpack(xs) }
  table.sort(s)
  local n = #s
  return n % 2 == 1 and s[(n + 1) // 2] or 0.5 * (s[n // 2] + s[n // 2 + 1])
end

-- Row a over row b (Talus over a peer at the same thread count, or a code's two threads
-- over its one): the median over the rounds of the ratio of the two runs of one round
-- (neighbours in time), not the ratio of the medians.
function peers.ratio(a, b)
  local r = {}
  for k, rate in ipairs(b.rates) do r[k] = a.rates[k] / rate end
  return peers.median(r)
end

-- Prints each row's median and best rate (with more than one round) and Talus's two
-- threads over its one.
function peers.print_rates(rows, rounds)
  local talus = {}
  for _, r in ipairs(rows) do
    if rounds > 1 then
      print(string.format("%-7s threads %d  median of %d rounds %.3g particle-steps/s (best %.3g)", r.code, r.threads,
        rounds, r.rate, r.best))
    end
    if r.code == "talus" then talus[r.threads] = r end
  end
  if talus[1] and talus[2] then
    print(string.format("Talus at 2 threads: %.2f x its speed at 1 (median over the rounds)",
      peers.ratio(talus[2], talus[1])))
  end
end

-- Date, commit and machine for a results table (the machine: its name and architecture,
-- the processor's model and how many CPUs: the development VM's host hardware changes
-- between sessions, and with it every code's speed); the path of a new table,
-- bench/results/<date>T<hhmmss>-<name>.csv (UTC; to the second, so that a later run never
-- replaces an earlier one's file: by the minute, two short runs shared one name).
function peers.stamp()
  local function first_line(cmd) return io.popen(cmd .. " 2>/dev/null"):read("l") end
  local cpu = first_line("sed -n 's/^model name[[:space:]]*: *//p' /proc/cpuinfo | head -1")
  local machine = table.concat({ first_line("uname -n -m") or "unknown", cpu or "", (first_line("nproc") or "?") .. " cpus" },
    " "):gsub(",", ";")
  return os.date("!%Y-%m-%d"), first_line("git rev-parse --short HEAD") or "unknown", machine
end
function peers.results_path(name)
  os.execute("mkdir -p bench/results")
  return string.format("bench/results/%s-%s.csv", os.date("!%Y-%m-%dT%H%M%S"), name)
end

return peers
