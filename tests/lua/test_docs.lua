-- Every ```lua block in docs/*.md and README.md runs, each as its own chunk with its own
-- globals (falling back to _G), one test case per block named "<file>:<line>". Blocks
-- write only through talus.out(...), which points into a temporary directory here.
local test = require "talus.test"
local talus = require "talus"

-- The repository root: two levels above this file (tests/lua/test_docs.lua).
local here = debug.getinfo(1, "S").source:gsub("^@", "")
local root = here:match("^(.*)/tests/lua/[^/]*$") or "."

local function shell_quote(s) return "'" .. s:gsub("'", "'\\''") .. "'" end

local function markdown_files()
  local files = {}
  local p = assert(io.popen("ls " .. shell_quote(root .. "/docs")))
  for name in p:lines() do
    if name:match("%.md$") then files[#files + 1] = "docs/" .. name end
  end
  p:close()
  table.sort(files)
  files[#files + 1] = "README.md"
  return files
end

-- The ```lua blocks of a file: {line = line of the opening fence, code = text}.
local function lua_blocks(path)
  local f = assert(io.open(root .. "/" .. path, "r"))
  local blocks, cur, n = {}, nil, 0
  for line in f:lines() do
    n = n + 1
    if cur then
      if line:match("^%s*```%s*$") then
        blocks[#blocks + 1] = cur
        cur = nil
      else
        cur.lines[#cur.lines + 1] = line
      end
    elseif line:match("^%s*```lua%s*$") then
      cur = { line = n, lines = {} }
    end
  end
  f:close()
  if cur then error(path .. ":" .. cur.line .. ": ```lua block is not closed") end
  return blocks
end

-- The output directory of the examples: $TALUS_TEST_OUT/docs, else a fresh temporary
-- directory (removed again by the last case). Emptied first: it is ours alone.
local base = os.getenv("TALUS_TEST_OUT")
local temporary = not (base and base ~= "")
if temporary then
  base = os.tmpname()
  os.remove(base)
else
  base = base .. "/docs"
end
os.execute("rm -rf " .. shell_quote(base))
assert(os.execute("mkdir -p " .. shell_quote(base)))

local count = 0
for _, path in ipairs(markdown_files()) do
  for _, b in ipairs(lua_blocks(path)) do
    count = count + 1
    local name = path .. ":" .. b.line
    test.case(name, function()
      -- Pad with empty lines so that error positions are lines of the Markdown file.
      local code = string.rep("\n", b.line) .. table.concat(b.lines, "\n") .. "\n"
      local env = setmetatable({}, { __index = _G })
      local chunk, err = load(code, "@" .. path, "t", env)
      if not chunk then error(name .. ": does not compile: " .. err, 0) end
      talus.out_dir = base .. "/" .. path:gsub("[/.]", "_") .. "_" .. b.line
      -- Keep the examples' printing out of the test log; show it when a block fails.
      local printed = {}
      local real_print = print
      _G.print = function(...)
        local parts = table.pack(...)
        for i = 1, parts.n do parts[i] = tostring(parts[i]) end
        printed[#printed + 1] = table.concat(parts, "\t", 1, parts.n)
      end
      local ok, msg = xpcall(chunk, debug.traceback)
      _G.print = real_print
      if not ok then
        local out = #printed > 0 and ("\noutput:\n" .. table.concat(printed, "\n")) or ""
        error(string.format("the ```lua block at %s fails:\n%s%s", name, tostring(msg), out), 0)
      end
    end)
  end
end

test.case("docs have lua examples", function()
  test.is_true(count > 0, "found no ```lua blocks in docs/*.md and README.md")
  if temporary then os.execute("rm -rf " .. shell_quote(base)) end
end)
