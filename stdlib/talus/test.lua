-- The Lua test library used by `talus test`. A test file declares cases:
--   local test = require "talus.test"
--   test.case("free fall", function()
--     ...
--     test.near(z, z0 - 0.5 * g * t * t, 1e-9)
--   end)
-- and `talus test FILE` runs each case, printing ok or FAIL with the message.
local test = { _cases = {} }

function test.case(name, fn)
  assert(type(name) == "string" and type(fn) == "function", "test.case(name, function)")
  test._cases[#test._cases + 1] = { name = name, fn = fn }
end

local function fail(msg, level) error(msg, (level or 1) + 2) end

-- |a - b| <= tol * max(|b|, tiny): a relative tolerance (absolute when b is 0).
function test.near(a, b, tol, what)
  tol = tol or 1e-9
  if type(a) ~= "number" or type(b) ~= "number" then
    fail(string.format("%snear: expected two numbers, got %s and %s", what and (what .. ": ") or "", type(a), type(b)))
  end
  local scale = math.abs(b) > 0 and math.abs(b) or 1
  if not (math.abs(a - b) <= tol * scale) then
    fail(string.format("%sexpected %.17g within %g (relative) of %.17g, off by %.3g",
      what and (what .. ": ") or "", a, tol, b, math.abs(a - b) / scale))
  end
end

function test.equal(a, b, what)
  if a ~= b then
    fail(string.format("%sexpected %s, got %s", what and (what .. ": ") or "", tostring(b), tostring(a)))
  end
end

function test.is_true(v, what)
  if not v then fail((what or "expected a true value") .. ", got " .. tostring(v)) end
end

-- Calls fn, which must raise an error whose message contains `text` (plain text).
-- Returns the message.
function test.raises(fn, text)
  local ok, msg = pcall(fn)
  if ok then fail("expected an error containing '" .. text .. "', but none was raised") end
  msg = tostring(msg)
  if not msg:find(text, 1, true) then
    fail("expected an error containing '" .. text .. "', got: " .. msg)
  end
  return msg
end

-- A directory for a test's files: $TALUS_TEST_OUT/<tag> (make test sets it to the build
-- tree), else a fresh name in the system's temporary directory. Created if missing.
function test.out_dir(tag)
  local base = os.getenv("TALUS_TEST_OUT")
  local dir
  if base and base ~= "" then
    dir = base .. "/" .. tag
  else
    dir = os.tmpname()
    os.remove(dir)
    dir = dir .. "_" .. tag
  end
  os.execute("mkdir -p '" .. dir .. "'")
  return dir
end

-- Runs a test file: returns the numbers of passed and failed cases.
function test.run_file(path)
  test._cases = {}
  local chunk, err = loadfile(path)
  if not chunk then
    print("FAIL  " .. path .. "\n      " .. err)
    return 0, 1
  end
  local ok, lerr = xpcall(chunk, debug.traceback)
  if not ok then
    print("FAIL  " .. path .. " (while loading)\n      " .. tostring(lerr):gsub("\n", "\n      "))
    return 0, 1
  end
  local passed, failed = 0, 0
  for _, c in ipairs(test._cases) do
    local t0 = os.clock()
    local cok, cerr = xpcall(c.fn, debug.traceback)
    local dt = os.clock() - t0
    if cok then
      passed = passed + 1
      print(string.format("ok    %s: %s (%.2f s)", path, c.name, dt))
    else
      failed = failed + 1
      print(string.format("FAIL  %s: %s\n      %s", path, c.name, tostring(cerr):gsub("\n", "\n      ")))
    end
    io.stdout:flush()
  end
  if #test._cases == 0 then
    print("FAIL  " .. path .. ": no test cases (declare them with test.case)")
    failed = 1
  end
  return passed, failed
end

return test
