-- Option tables of the Lua library (genesis, lab tests): unknown keys are errors that
-- name the key and the close matches, missing required keys are errors naming them.
local options = {}

-- Edit distance with adjacent transpositions (optimal string alignment), for "did you
-- mean": "rtae" is one edit from "rate".
local function distance(a, b)
  local d = {}
  for i = 0, #a do d[i] = { [0] = i } end
  for j = 0, #b do d[0][j] = j end
  for i = 1, #a do
    for j = 1, #b do
      local cost = a:sub(i, i) == b:sub(j, j) and 0 or 1
      d[i][j] = math.min(d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost)
      if i > 1 and j > 1 and a:sub(i, i) == b:sub(j - 1, j - 1) and a:sub(i - 1, i - 1) == b:sub(j, j) then
        d[i][j] = math.min(d[i][j], d[i - 2][j - 2] + 1)
      end
    end
  end
  return d[#a][#b]
end

-- Errors (at the caller's caller) unless t is a table whose keys are all in `allowed`.
function options.check(t, fn, allowed)
  if type(t) ~= "table" then error(fn .. ": expected an option table", 3) end
  local ok = {}
  for _, k in ipairs(allowed) do ok[k] = true end
  for k in pairs(t) do
    if not ok[k] then
      local key, close = tostring(k), {}
      for _, a in ipairs(allowed) do
        if distance(key, a) <= math.max(1, #key // 3) then close[#close + 1] = a end
      end
      table.sort(close)
      local names = {}
      for i, a in ipairs(allowed) do names[i] = a end
      table.sort(names)
      local hint = #close > 0 and ("; did you mean " .. table.concat(close, " or ") .. "?") or ""
      error(string.format("%s: unknown option '%s'%s (known: %s)", fn, key, hint, table.concat(names, ", ")), 3)
    end
  end
end

-- t[key], or an error naming the missing option.
function options.need(t, key, fn)
  if t[key] == nil then error(fn .. ": missing option '" .. key .. "'", 3) end
  return t[key]
end

return options
