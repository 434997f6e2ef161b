<?xml version="1.0"?>
<!-- A stabiliplus-format contact set: three ground contacts of a 1 kg robot (cf. robot_4.xml). -->
<data>
    <robot name='tripod'>
        <Mass mass='1.0'/>
        <NumFeet n_feet='3' />
        <ContactPoint name='contact_1'>
            <friction mu='0.5'/>
            <flim fmax='10' fmin='0'/>
            <matrix name='position' row='3' column='1'>
                <line><v>0.0</v></line>
                <line><v>1.0</v></line>
                <line><v>0.0</v></line>
            </matrix>
            <rotation phi='0' theta='0' psi='0' />
        </ContactPoint>
        <ContactPoint name='contact_2'>
            <friction mu='0.5'/>
            <flim fmax='10' fmin='0'/>
            <matrix name='position' row='3' column='1'>
                <line><v>0.86603</v></line>
                <line><v>-0.5</v></line>
                <line><v>0.0</v></line>
            </matrix>
            <rotation phi='0' theta='0' psi='0' />
        </ContactPoint>
        <ContactPoint name='contact_3'>
            <friction mu='0.5'/>
            <flim fmax='10' fmin='0'/>
            <matrix name='position' row='3' column='1'>
                <line><v>-0.86603</v></line>
                <line><v>-0.5</v></line>
                <line><v>0.0</v></line>
            </matrix>
            <rotation phi='0' theta='0' psi='0' />
        </ContactPoint>
    </robot>
    <!-- <accelerations><matrix name='ignored' row='3' column='1'><line><v>9</v></line></matrix></accelerations> -->
    <accelerations>
        <matrix name='gravity' row='3' column='1'>
            <line><v>0.0</v></line>
            <line><v>0.0</v></line>
            <line><v>-9.81</v></line>
        </matrix>
    </accelerations>
</data>
