-- The REPL driven through standard input (not a terminal): expressions are printed,
-- multi-line input waits for the end of the chunk, engine objects work, and an error is
-- reported without ending the session.
local talus = require "talus"
local test = require "talus.test"

local out_dir = test.out_dir

local function quote(s) return "'" .. s:gsub("'", "'\\''") .. "'" end

-- Feeds `input` to the REPL; returns the output lines (stdout and stderr, in order)
-- and whether it exited with status 0.
local function repl(input)
  local path = out_dir("repl") .. "/input.txt"
  local f = assert(io.open(path, "w"))
  f:write(input)
  f:close()
  local p = assert(io.popen(quote(talus.executable) .. " < " .. quote(path) .. " 2>&1"))
  local out = p:read("a")
  local ok, how, code = p:close()
  os.remove(path)
  local lines = {}
  for line in out:gmatch("([^\n]*)\n") do lines[#lines + 1] = line end
  return lines, ok and how == "exit" and code == 0, out
end

local function index_of(lines, pred, from)
  for i = from or 1, #lines do if pred(lines[i]) then return i end end
end

test.case("an expression prints its value", function()
  local lines, ok, out = repl("1 + 2\n2^10\n'a' .. 'b'\n")
  test.is_true(ok, "exit status 0 at the end of input")
  test.equal(#lines, 3, "one line per expression: " .. out)
  test.equal(lines[1], "3")
  test.equal(tonumber(lines[2]), 1024.0)
  test.equal(lines[3], '"ab"', "strings are shown quoted")
end)

test.case("a multi-line function definition waits for its end", function()
  local lines, ok, out = repl("function sq(x)\n  local y = x * x\n  return y\nend\nsq(12)\nt = {1,\n  2,\n  3}\nmath.max(t[1],\n  t[3],\n  t[2])\n")
  test.is_true(ok, "exit status 0")
  test.equal(#lines, 2, "only the expressions print: " .. out)
  test.equal(lines[1], "144", "the function defined over four lines works")
  test.equal(lines[2], "3", "a call spread over three lines, on a table built over three")
end)

test.case("a model and a ball: the printed mass is 4/3 pi 2650", function()
  local lines, ok, out = repl("m = talus.model{}\nm:ball{pos = {0, 0, 0}, radius = 1}.mass\nm.ball_count\n")
  test.is_true(ok, "exit status 0")
  test.equal(#lines, 2, "two results: " .. out)
  test.near(tonumber(lines[1]), 4 / 3 * math.pi * 2650, 1e-12, "mass of a unit ball of default density")
  test.equal(lines[2], "1", "ball count")
end)

test.case("the REPL goes on after an error", function()
  local input = table.concat({
    "m = talus.model{}",
    "m:ball{pos = {0, 0, 0}, radius = -1}",
    "print('after the engine error', m.ball_count)",
    "x = = 1",
    "print('after the syntax error')",
    "error('oops')",
    "6 * 7",
  }, "\n") .. "\n"
  local lines, ok, out = repl(input)
  test.is_true(ok, "exit status 0 at the end of input")
  local e1 = index_of(lines, function(l) return l:find("invalid radius -1", 1, true) end)
  test.is_true(e1 ~= nil, "the engine error is shown: " .. out)
  test.is_true(lines[e1]:find("stdin:1:", 1, true) ~= nil, "with its position: " .. lines[e1])
  local a1 = index_of(lines, function(l) return l == "after the engine error\t0" end)
  test.is_true(a1 ~= nil and a1 > e1, "runs on, and no ball was created: " .. out)
  local e2 = index_of(lines, function(l) return l:find("stdin:1:", 1, true) ~= nil end, a1)
  test.is_true(e2 ~= nil, "the syntax error is shown: " .. out)
  local a2 = index_of(lines, function(l) return l == "after the syntax error" end, e2)
  test.is_true(a2 ~= nil, "runs on after the syntax error: " .. out)
  local e3 = index_of(lines, function(l) return l:find("oops", 1, true) end, a2)
  test.is_true(e3 ~= nil, "the raised error is shown: " .. out)
  test.equal(lines[#lines], "42", "the last expression after the errors")
end)
