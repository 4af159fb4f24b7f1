" lbr, the modeling language of lbrm (a Modelica 3.6 subset)
autocmd BufNewFile,BufRead *.lbr setfiletype lbr
