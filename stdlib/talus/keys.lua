-- The keys of a table other than its array part (1..#t), sorted by their text: the fixed
-- order in which talus.repr prints a table and a lab checkpoint saves one, so the same
-- table always gives the same text.
return function(t)
  local n, keys = #t, {}
  for k in pairs(t) do
    if not (math.type(k) == "integer" and k >= 1 and k <= n) then keys[#keys + 1] = k end
  end
  table.sort(keys, function(a, b) return tostring(a) < tostring(b) end)
  return keys
end
