package MoLib
end MoLib;
